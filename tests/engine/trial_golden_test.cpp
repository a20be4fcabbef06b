// A trial's recorded content pinned across builds (as Box2D's cross-platform determinism test
// pins its world): two trials on `small` against golden digests of everything the store holds
// of them but wall-clock times and the code version (Store::content_digest). The g++ -O3 build,
// the clang sanitized build and any later build must record the same bits; the other
// determinism tests only compare two runs in one process.
//
// When this fails, either the change meant to change what a trial records (a new default, a new
// column, a fix in the simulation or the filter) and the golden values below are updated in the
// same commit, saying so; or it did not, and the build or the change broke determinism. The
// digests were first taken 2026-12-16 on Debian 12 x86-64 with g++ 12 -O3 and clang 14 -O1
// ASan+UBSan, which give the values below. A build that gives others from the same code (another
// compiler, libm or floating-point flags; our targets build with -ffp-contract=off and without
// -ffast-math for this) breaks the promise that a seed reproduces a trial: record the trial with
// both builds and compare their robot_steps rows for the first step that differs.
#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>
#include <string>

#include "explora/config.h"
#include "explora/scenario.h"
#include "explora/store.h"
#include "explora/trial.h"

namespace explora {
namespace {

namespace fs = std::filesystem;

struct Golden {
  const char* slam;
  const char* digest;
};
void PrintTo(const Golden& g, std::ostream* os) { *os << g.slam << " trial, golden digest " << g.digest; }

// what `explora run small --robots 2 --seed 1 --slam S --set simulation.max_steps=300` records
std::string recorded_digest(const std::string& slam) {
  const fs::path dir = fs::temp_directory_path() / ("explora_golden_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path db = dir / (slam + ".db");
  fs::remove(db);
  const Scenario scenario = load_scenario("small");
  TrialConfig config;
  apply_scenario_defaults(config, scenario);
  config.robots = 2;
  config.seed = 1;
  config.planner.name = "nearest-frontier";
  config.slam.backend = slam;
  config.simulation.max_steps = 300;
  validate_config(config);
  std::string digest;
  {
    auto store = Store::open(db.string(), OpenMode::kReadWrite);
    auto recorder = store->make_recorder();
    Trial trial(scenario, config);
    trial.run(recorder.get());
    digest = store->content_digest(trial.info().trial_id);
  }
  fs::remove_all(dir);
  return digest;
}

class TrialGolden : public ::testing::TestWithParam<Golden> {};

TEST_P(TrialGolden, RecordsTheSameBitsInEveryBuild) {
  const Golden g = GetParam();
  EXPECT_EQ(recorded_digest(g.slam), g.digest)
      << "the " << g.slam << " trial on small recorded other bits than the golden digest: see this file's "
      << "header for what that means and when to update it";
}

INSTANTIATE_TEST_SUITE_P(Small, TrialGolden,
                         ::testing::Values(Golden{"none", "7aa3caf562014e85"}, Golden{"ekf", "f325fe0432702f0c"}),
                         [](const auto& info) { return std::string(info.param.slam); });

}  // namespace
}  // namespace explora
