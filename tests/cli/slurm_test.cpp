// `explora campaign slurm` on a real single-node Slurm (munge, slurmctld and slurmd on localhost,
// started here by tools/slurm/local-slurm.sh and stopped at the end, even on failure): the array
// job runs the shards, the dependent job merges them, and the merged store holds the same trials
// as the same campaign run on one machine.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <thread>

#include "explora/store.h"
#include "support/shell.h"
#include "support/stored_trials.h"

namespace explora {
namespace {

using testing::trial_digests;

namespace fs = std::filesystem;

using Output = explora::testing::CommandOutput;

Output shell(const std::string& cmd) { return explora::testing::run_shell(cmd); }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

const std::string kScript = std::string(EXPLORA_SOURCE_DIR) + "/tools/slurm/local-slurm.sh";

// the daemons stop when the test ends, however it ends
class LocalSlurm {
 public:
  explicit LocalSlurm(fs::path dir) : dir_(std::move(dir)) {}
  ~LocalSlurm() { stop(); }
  void stop() {
    if (!stopped_) shell(kScript + " stop " + dir_.string());
    stopped_ = true;
  }
  Output start() { return shell(kScript + " start " + dir_.string()); }
  std::string env() const { return "SLURM_CONF=" + (dir_ / "slurm.conf").string() + " "; }

 private:
  fs::path dir_;
  bool stopped_ = false;
};

std::string job_state(const std::string& env, const std::string& job) {
  const Output o = shell(env + "scontrol show job " + job);
  std::smatch m;
  if (std::regex_search(o.text, m, std::regex("JobState=([A-Z_]+)"))) return m[1];
  return "";
}

TEST(Slurm, AnArrayJobAndItsMergeJobRecordWhatOneMachineRecords) {
  if (geteuid() != 0) GTEST_SKIP() << "the Slurm test starts munged and slurmd, which needs root";
  const fs::path dir = fs::temp_directory_path() / ("explora_slurm_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  LocalSlurm slurm(dir / "slurm");
  const Output started = slurm.start();
  if (started.status == 77) GTEST_SKIP() << "Slurm is not available here: " << started.text;
  ASSERT_EQ(started.status, 0) << started.text;

  const fs::path campaign = dir / "tiny.yaml";
  std::ofstream(campaign) << "name: slurm-tiny\nscenarios: [small]\nplanners: [nearest-frontier]\nslam: [none]\n"
                             "robots: [1, 2]\nseeds: {count: 2}\nsweep: {simulation.max_steps: [60]}\n";
  const fs::path out = dir / "out";
  const std::string explora = EXPLORA_BINARY;
  const Output wrote = shell(explora + " campaign slurm " + campaign.string() + " --tasks 3 -o " + out.string());
  ASSERT_EQ(wrote.status, 0) << wrote.text;

  const Output submitted = shell(slurm.env() + "bash " + (out / "submit.sh").string());
  ASSERT_EQ(submitted.status, 0) << submitted.text;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(submitted.text, m, std::regex("array_job=(\\d+) merge_job=(\\d+)"))) << submitted.text;
  const std::string merge_job = m[2];

  // bounded wait for the merge job, which runs only after every array task succeeded
  std::string state;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(180);
  while (std::chrono::steady_clock::now() < deadline) {
    state = job_state(slurm.env(), merge_job);
    if (state == "COMPLETED" || state == "FAILED" || state == "CANCELLED" || state == "TIMEOUT" ||
        state == "NODE_FAIL" || state == "OUT_OF_MEMORY")
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  std::string logs;
  for (const char* f : {"shard-0.out", "shard-1.out", "shard-2.out", "merge.out"})
    logs += std::string("--- ") + f + "\n" + read(out / "logs" / f);
  ASSERT_EQ(state, "COMPLETED") << logs;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(fs::exists(out / ("shard-" + std::to_string(i) + ".db"))) << i;
  EXPECT_NE(read(out / "logs" / "merge.out").find("4 trials merged from 3 shards"), std::string::npos) << logs;

  const Output local = shell(explora + " campaign run " + campaign.string() + " --db " + (dir / "local.db").string());
  ASSERT_EQ(local.status, 0) << local.text;
  const auto expected = trial_digests(dir / "local.db");
  ASSERT_EQ(expected.size(), 4u);
  EXPECT_EQ(trial_digests(out / "campaign.db"), expected);
  slurm.stop();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace explora
