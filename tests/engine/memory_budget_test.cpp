// The memory estimate of a trial, checked against the arrays a real trial allocates, and the
// budget that refuses a trial before it allocates anything.
#include "explora/memory_budget.h"

#include <gtest/gtest.h>

#include "explora/config.h"
#include "explora/error.h"
#include "explora/slam/ekf.h"
#include "explora/slam/pf.h"
#include "explora/scenario.h"
#include "explora/trial.h"

namespace explora {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;

std::string refusal(const Scenario& scenario, const TrialConfig& config, double budget_mb) {
  ResourceLimits limits;
  limits.memory_budget_mb = budget_mb;
  try {
    Trial trial(scenario, config, limits);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MemoryBudget, TheEstimatedRasterIsTheOneTheWorldBuilds) {
  const Scenario scenario = load_scenario("blocks");
  for (double resolution : {0.1, 0.05, 0.037}) {
    TrialConfig config;
    config.grid.resolution = resolution;
    const MemoryEstimate e = estimate_trial_memory(scenario, config);
    const World world(scenario, config.grid.resolution, config.grid.margin);
    EXPECT_EQ(e.grid_width, world.geometry().width) << resolution;
    EXPECT_EQ(e.grid_height, world.geometry().height) << resolution;
    EXPECT_EQ(e.grid_cells, static_cast<double>(world.geometry().size())) << resolution;
  }
}

TEST(MemoryBudget, GrowsWithTheSlamStateItCounts) {
  const Scenario scenario = load_scenario("blocks");
  TrialConfig config;
  config.robots = 5;
  const double none = estimate_trial_memory(scenario, config).slam_bytes;
  EXPECT_EQ(none, 0.0);
  config.slam.backend = "ekf";
  const double ekf_1000 = estimate_trial_memory(scenario, config).slam_bytes;
  config.slam.settings<EkfConfig>().max_landmarks = 2000;
  const double ekf_2000 = estimate_trial_memory(scenario, config).slam_bytes;
  // a dense covariance: twice the landmarks, about four times the bytes
  EXPECT_NEAR(ekf_2000 / ekf_1000, 4.0, 0.05);
  EXPECT_NEAR(ekf_1000, 2 * 3015.0 * 3015.0 * 8, 1.0);
  config.slam.backend = "pf";
  config.slam.settings<PfConfig>().particles = 100;
  const double pf_100 = estimate_trial_memory(scenario, config).slam_bytes;
  config.slam.settings<PfConfig>().particles = 400;
  EXPECT_NEAR(estimate_trial_memory(scenario, config).slam_bytes / pf_100, 4.0, 1e-9);
}

// grid.anchoring: the submaps' sum, cover and boxes, each robot's open submap, and with
// grid.control_grid "plain" the second grid the controller reads and the planner's grid
// (grid.control_obstacles)
TEST(MemoryBudget, CountsTheAnchoredSubmapsAndTheControlGrid) {
  const Scenario scenario = load_scenario("blocks");
  TrialConfig config;
  config.robots = 3;
  config.slam.backend = "ekf";
  config.grid.anchoring = "none";
  const MemoryEstimate plain = estimate_trial_memory(scenario, config);
  config.grid.anchoring = "landmarks";
  const MemoryEstimate anchored = estimate_trial_memory(scenario, config);
  config.grid.control_obstacles = "none";
  const MemoryEstimate without_planning_grid = estimate_trial_memory(scenario, config);
  config.grid.control_grid = "anchored";
  config.grid.control_obstacles = "kept";
  const MemoryEstimate without_control_grid = estimate_trial_memory(scenario, config);
  EXPECT_NEAR((anchored.grid_bytes - plain.grid_bytes) / plain.grid_cells, 8 + 1 + 2 * 16 + 2 * 3 + 10 + 15, 1e-9);
  EXPECT_NEAR((anchored.grid_bytes - without_planning_grid.grid_bytes) / plain.grid_cells, 15, 1e-9);
  EXPECT_NEAR((without_planning_grid.grid_bytes - without_control_grid.grid_bytes) / plain.grid_cells, 10, 1e-9);
  EXPECT_EQ(anchored.slam_bytes, plain.slam_bytes);
  // where the plain grid is kept, nothing is counted
  config.grid.control_grid = "plain";
  config.slam.backend = "pf";
  const double pf_anchored = estimate_trial_memory(scenario, config).grid_bytes;
  config.grid.anchoring = "none";
  EXPECT_EQ(pf_anchored, estimate_trial_memory(scenario, config).grid_bytes);
}

TEST(MemoryBudget, ATrialWithinTheBudgetRuns) {
  const Scenario scenario = load_scenario("small");
  TrialConfig config;
  config.simulation.max_steps = 5;
  EXPECT_LT(estimate_trial_memory(scenario, config).total_bytes(), 64 * kMiB);
  EXPECT_EQ(refusal(scenario, config, 64), "");
}

TEST(MemoryBudget, ATooFineGridIsRefusedWithTheNumbersBeforeAnythingIsAllocated) {
  const Scenario scenario = load_scenario("small");
  TrialConfig config;
  // 10^12 cells: allocating any of it would throw bad_alloc or take the machine down
  config.grid.resolution = 2e-5;
  const std::string what = refusal(scenario, config, 4096);
  EXPECT_NE(what.find(scenario.source_path + ": key 'memory_budget_mb' = '4096': the trial would need about"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("cells at 2e-05 m"), std::string::npos) << what;
  EXPECT_NE(what.find("more than this budget of MiB; raise it with --memory-budget or coarsen grid.resolution"),
            std::string::npos)
      << what;
}

TEST(MemoryBudget, AHugeEkfStateIsRefusedNamingTheCovariance) {
  const Scenario scenario = load_scenario("small");
  TrialConfig config;
  config.slam.backend = "ekf";
  config.slam.settings<EkfConfig>().max_landmarks = 100000;  // a 300 003-row covariance: 1.3 TiB
  const std::string what = refusal(scenario, config, 4096);
  EXPECT_NE(what.find("ekf covariance of 300003 x 300003 (max_landmarks 100000"), std::string::npos) << what;
}

TEST(MemoryBudget, TheBudgetItselfMustBePositive) {
  for (double bad : {0.0, -1.0, std::nan("")}) {
    ResourceLimits limits;
    limits.memory_budget_mb = bad;
    EXPECT_THROW(limits.validate(), InputError) << bad;
  }
}

TEST(MemoryBudget, ThreadsAreZeroForOnePerCoreOrACount) {
  ResourceLimits limits;
  limits.threads = -1;
  try {
    limits.validate();
    FAIL() << "a negative thread count passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
  }
  limits.threads = 0;
  EXPECT_NO_THROW(limits.validate());
  EXPECT_GE(limits.thread_count(), 1);
  limits.threads = 3;
  EXPECT_EQ(limits.thread_count(), 3);
}

TEST(MemoryBudget, EachThreadCountsItsScanMarksAndSearchArrays) {
  const Scenario scenario = load_scenario("blocks");
  TrialConfig config;
  const MemoryEstimate one = estimate_trial_memory(scenario, config, 1);
  const MemoryEstimate four = estimate_trial_memory(scenario, config, 4);
  EXPECT_DOUBLE_EQ(four.grid_bytes - one.grid_bytes, 3 * 26 * one.grid_cells);  // 26 bytes a cell a thread
}

}  // namespace
}  // namespace explora
