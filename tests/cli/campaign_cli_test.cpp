// `explora campaign` and `explora db merge`, run as a user would run them: plan, run with 2 jobs,
// rerun, shards merged, Slurm environment, bad files, SIGINT and kill -9 mid-run then resume.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "explora/campaign.h"
#include "explora/store.h"
#include "support/shell.h"
#include "support/stored_trials.h"
#include "support/raw_sql.h"

namespace explora {
namespace {

using testing::trial_digests;

namespace fs = std::filesystem;

using Output = explora::testing::CommandOutput;

Output run(const std::string& args, const std::string& env = "") {
  return explora::testing::run_shell(env + " " + std::string(EXPLORA_BINARY) + " " + args);
}

// the explora command as a child process, to signal it mid-run
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    std::vector<char*> argv{const_cast<char*>(EXPLORA_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(EXPLORA_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

// count(*) of a query on a store another process is writing (0 while the file is not there yet)
int count(const fs::path& db, const char* sql) {
  if (!fs::exists(db)) return 0;
  sqlite3* h = nullptr;
  int n = 0;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(h, 5000);
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(h, sql, -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW) n = sqlite3_column_int(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return n;
}

// waits (bounded) until a query counts at least `n`; false when the child ended or time ran out
bool wait_for(const fs::path& db, const char* sql, int n, pid_t child) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (std::chrono::steady_clock::now() < deadline) {
    if (count(db, sql) >= n) return true;
    int status = 0;
    if (waitpid(child, &status, WNOHANG) == child) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::string integrity(const fs::path& db) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(h, "PRAGMA integrity_check", -1, &s, nullptr);
  std::string out = sqlite3_step(s) == SQLITE_ROW ? reinterpret_cast<const char*>(sqlite3_column_text(s, 0)) : "";
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

class CampaignCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("explora_campaign_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

constexpr const char* kTiny = R"(name: tiny
scenarios: [small]
planners: [nearest-frontier]
slam: [none]
robots: [1, 2]
seeds: {count: 2}
sweep:
  simulation.max_steps: [60]
  recording.grid_every: [20]
)";

// trials long enough to be caught mid-run
constexpr const char* kLonger = R"(name: longer
scenarios: [small]
planners: [nearest-frontier]
robots: [1, 2]
seeds: {count: 4}
sweep:
  simulation.max_steps: [300]
)";

TEST_F(CampaignCli, PlanPrintsEveryTrialWithItsId) {
  const fs::path file = write("tiny.yaml", kTiny);
  const Output o = run("campaign plan " + file.string());
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("campaign tiny: 4 trials"), std::string::npos) << o.text;
  for (const TrialSpec& s : expand_campaign(load_campaign(file.string())))
    EXPECT_NE(o.text.find(s.trial_id), std::string::npos) << s.trial_id << "\n" << o.text;
  const Output shard = run("campaign plan " + file.string() + " --shard 1/2");
  ASSERT_EQ(shard.status, 0) << shard.text;
  EXPECT_NE(shard.text.find("2 trials of 4 in shard 1/2"), std::string::npos) << shard.text;
}

TEST_F(CampaignCli, RunsInParallelResumesAndMergesShardsToTheSameTrials) {
  const fs::path file = write("tiny.yaml", kTiny);
  const fs::path db = dir_ / "all.db";
  const Output first = run("campaign run " + file.string() + " --db " + db.string() + " --jobs 2");
  ASSERT_EQ(first.status, 0) << first.text;
  EXPECT_NE(first.text.find("4 trials, 0 already recorded, 4 finished, 0 failed, 0 errors, 0 not run"),
            std::string::npos)
      << first.text;
  // not a terminal: progress comes as lines
  EXPECT_NE(first.text.find("campaign: 4/4 done"), std::string::npos) << first.text;

  const Output again = run("campaign run " + file.string() + " --db " + db.string());
  ASSERT_EQ(again.status, 0) << again.text;
  EXPECT_NE(again.text.find("4 already recorded, 0 finished"), std::string::npos) << again.text;
  EXPECT_EQ(again.text.find("warning"), std::string::npos) << "recorded by this very build\n" << again.text;

  // shard 0 from the command line, shard 1 from a Slurm array task's environment
  const Output s0 = run("campaign run " + file.string() + " --shard 0/2 --db " + (dir_ / "s0.db").string());
  ASSERT_EQ(s0.status, 0) << s0.text;
  EXPECT_NE(s0.text.find("2 trials in shard 0/2"), std::string::npos) << s0.text;
  const Output s1 = run("campaign run " + file.string() + " --db " + (dir_ / "s1.db").string(),
                        "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2");
  ASSERT_EQ(s1.status, 0) << s1.text;
  EXPECT_NE(s1.text.find("2 trials in shard 1/2"), std::string::npos) << s1.text;

  const std::string merge = "db merge " + (dir_ / "merged.db").string() + " " + (dir_ / "s0.db").string() + " " +
                            (dir_ / "s1.db").string();
  const Output m = run(merge);
  ASSERT_EQ(m.status, 0) << m.text;
  EXPECT_NE(m.text.find("4 trials merged from 2 shards"), std::string::npos) << m.text;
  const Output m2 = run(merge);
  ASSERT_EQ(m2.status, 0) << m2.text;
  EXPECT_NE(m2.text.find("0 trials merged from 2 shards, 4 already present"), std::string::npos) << m2.text;

  const auto expected = trial_digests(db);
  ASSERT_EQ(expected.size(), 4u);
  EXPECT_EQ(trial_digests(dir_ / "merged.db"), expected);
  EXPECT_EQ(integrity(dir_ / "merged.db"), "ok");
}

TEST_F(CampaignCli, ResumingOnTrialsOfAnotherBuildWarns) {
  const fs::path file = write("tiny.yaml", kTiny);
  const fs::path db = dir_ / "old.db";
  ASSERT_EQ(run("campaign run " + file.string() + " --db " + db.string()).status, 0);
  ASSERT_EQ(testing::execute_sql(db, "UPDATE trials SET code_version = '0.0.9+gold' WHERE seed = 1"), SQLITE_OK);
  const Output again = run("campaign run " + file.string() + " --db " + db.string());
  ASSERT_EQ(again.status, 0) << again.text;
  EXPECT_NE(again.text.find("warning: 2 of the trials skipped as already recorded in " + db.string() +
                            " were recorded by explora 0.0.9+gold, not by this build"),
            std::string::npos)
      << again.text;
}

TEST_F(CampaignCli, BadInputExitsWithTwoAndALocatedMessage) {
  const fs::path file = write("bad.yaml", "name: bad\nscenarios: [small]\nrobots: [1, 0]\n");
  const Output o = run("campaign run " + file.string() + " --db " + (dir_ / "x.db").string());
  EXPECT_EQ(o.status, 2) << o.text;
  EXPECT_NE(o.text.find(file.string() + ":3:13"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("robots[1]"), std::string::npos) << o.text;
  const Output shard = run("campaign run " + write("ok.yaml", kTiny).string() + " --shard 2/2 --db x.db");
  EXPECT_EQ(shard.status, 2) << shard.text;
  EXPECT_NE(shard.text.find("2/2"), std::string::npos) << shard.text;
  const Output merge = run("db merge " + (dir_ / "m.db").string() + " " + file.string());
  EXPECT_EQ(merge.status, 2) << merge.text;
  EXPECT_NE(merge.text.find(file.string()), std::string::npos) << merge.text;
}

TEST_F(CampaignCli, KillNineLosesOnlyTheRunningTrialsAndARerunCompletesEachOnce) {
  const fs::path file = write("longer.yaml", kLonger);
  const fs::path db = dir_ / "k.db";
  const pid_t child = spawn({"campaign", "run", file.string(), "--db", db.string(), "--jobs", "2"}, dir_ / "k.log");
  ASSERT_GT(child, 0);
  const bool caught = wait_for(db, "SELECT count(*) FROM trials WHERE status = 'finished'", 1, child);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(caught) << "the campaign ended before a trial finished";
  const int finished_before = count(db, "SELECT count(*) FROM trials WHERE status = 'finished'");
  EXPECT_LT(finished_before, 8) << "the campaign finished before it could be killed";

  const Output rerun = run("campaign run " + file.string() + " --db " + db.string() + " --jobs 2");
  ASSERT_EQ(rerun.status, 0) << rerun.text;
  EXPECT_EQ(count(db, "SELECT count(*) FROM trials"), 8);
  EXPECT_EQ(count(db, "SELECT count(*) FROM trials WHERE status = 'finished'"), 8);
  EXPECT_EQ(count(db, "SELECT count(DISTINCT trial_id) FROM trials"), 8);
  EXPECT_EQ(integrity(db), "ok");
  // what was killed and resumed is what one uninterrupted run records
  const Output whole = run("campaign run " + file.string() + " --db " + (dir_ / "whole.db").string() + " --jobs 2");
  ASSERT_EQ(whole.status, 0) << whole.text;
  EXPECT_EQ(trial_digests(db), trial_digests(dir_ / "whole.db"));
}

TEST_F(CampaignCli, SigintStopsTakingTrialsAndLetsTheRunningOnesFinish) {
  const fs::path file = write("longer.yaml", kLonger);
  const fs::path db = dir_ / "i.db";
  const pid_t child = spawn({"campaign", "run", file.string(), "--db", db.string(), "--jobs", "1"}, dir_ / "i.log");
  ASSERT_GT(child, 0);
  const bool caught = wait_for(db, "SELECT count(*) FROM trials WHERE status = 'finished'", 1, child);
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(caught);
  ASSERT_TRUE(WIFEXITED(status));
  const int finished = count(db, "SELECT count(*) FROM trials WHERE status = 'finished'");
  // stopped early (130) unless the last trial was already running
  if (finished < 8) {
    EXPECT_EQ(WEXITSTATUS(status), 130);
  }
  EXPECT_EQ(count(db, "SELECT count(*) FROM trials WHERE status = 'running'"), 0) << "a running trial was abandoned";
  const Output rerun = run("campaign run " + file.string() + " --db " + db.string());
  ASSERT_EQ(rerun.status, 0) << rerun.text;
  EXPECT_NE(rerun.text.find(std::to_string(finished) + " already recorded"), std::string::npos) << rerun.text;
  EXPECT_EQ(count(db, "SELECT count(*) FROM trials WHERE status = 'finished'"), 8);
}

TEST_F(CampaignCli, SlurmWritesTheArrayTheMergeJobAndTheSubmitScript) {
  const fs::path file = write("tiny.yaml", kTiny);
  const fs::path out = dir_ / "slurm";
  const Output o = run("campaign slurm " + file.string() + " --tasks 3 -o " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  for (const char* f : {"array.sbatch", "merge.sbatch", "submit.sh"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(fs::status(out / "submit.sh").permissions() & fs::perms::owner_exec, fs::perms::none);
  std::ifstream in(out / "array.sbatch");
  const std::string array((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(array.find("#SBATCH --array=0-2"), std::string::npos) << array;
  EXPECT_NE(array.find(fs::canonical(EXPLORA_BINARY).string()), std::string::npos) << array;
  EXPECT_NE(array.find(fs::absolute(file).string()), std::string::npos) << array;
}

}  // namespace
}  // namespace explora
