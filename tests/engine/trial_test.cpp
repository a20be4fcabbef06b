// Full trials on the bundled `small` scenario, recorded in real SQLite files.
#include "explora/trial.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "explora/planner.h"
#include "explora/store.h"
#include "support/files.h"

namespace explora {
namespace {

using testing::temp_db;

namespace fs = std::filesystem;

TrialConfig small_config(int robots, std::uint64_t seed) {
  TrialConfig c;
  c.robots = robots;
  c.seed = seed;
  return c;
}

class SmallTrial : public ::testing::TestWithParam<int> {};

TEST_P(SmallTrial, ExploresAlmostAllReachableFreeSpace) {
  const Scenario scenario = load_scenario("small");
  const TrialConfig config = small_config(GetParam(), 1);
  const fs::path db = temp_db("small_" + std::to_string(GetParam()) + ".db");
  auto store = Store::open(db.string(), OpenMode::kReadWrite);
  auto recorder = store->make_recorder();
  Trial trial(scenario, config);
  const TrialResult r = trial.run(recorder.get());
  EXPECT_EQ(r.status, "finished") << r.reason;
  EXPECT_EQ(r.termination, "done") << r.reason;
  EXPECT_GE(r.metrics.explored_fraction, 0.95);
  EXPECT_GT(r.metrics.occupancy_accuracy, 0.95);
  EXPECT_LT(r.metrics.steps, config.simulation.step_cap(0.0)) << "small's cap is the least one";
  EXPECT_EQ(r.metrics.exploration_time_s, r.metrics.steps * config.simulation.dt);
  ASSERT_EQ(r.metrics.path_length_m.size(), static_cast<std::size_t>(GetParam()));
  for (double l : r.metrics.path_length_m) EXPECT_GT(l, 1.0);

  // what the store holds is what the trial did
  const auto stored = store->trial(trial.info().trial_id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->status, "finished");
  EXPECT_EQ(stored->steps, r.metrics.steps);
  const auto steps = store->robot_steps(trial.info().trial_id);
  EXPECT_EQ(steps.size(), static_cast<std::size_t>(r.metrics.steps * GetParam()));
  const auto team = store->team_steps(trial.info().trial_id);
  ASSERT_EQ(team.size(), static_cast<std::size_t>(r.metrics.steps));
  EXPECT_DOUBLE_EQ(team.back().record.explored_fraction, r.metrics.explored_fraction);
  for (std::size_t i = 1; i < team.size(); ++i)
    EXPECT_GE(team[i].record.explored_fraction, team[i - 1].record.explored_fraction);  // knowledge only grows
  EXPECT_FALSE(store->grids(trial.info().trial_id).empty());
  bool end_event = false;
  for (const auto& e : store->events(trial.info().trial_id)) end_event = end_event || e.type == "END";
  EXPECT_TRUE(end_event);
}

INSTANTIATE_TEST_SUITE_P(Robots, SmallTrial, ::testing::Values(1, 3));

TEST(Trial, SameSeedSameDatabaseContentOtherSeedDiffers) {
  const Scenario scenario = load_scenario("small");
  auto run_into = [&](const std::string& name, std::uint64_t seed) {
    const fs::path db = temp_db(name);
    auto store = Store::open(db.string(), OpenMode::kReadWrite);
    auto recorder = store->make_recorder();
    Trial trial(scenario, small_config(2, seed));
    trial.run(recorder.get());
    return std::make_pair(trial.info().trial_id, store->content_digest(trial.info().trial_id));
  };
  const auto a = run_into("det_a.db", 7);
  const auto b = run_into("det_b.db", 7);
  const auto c = run_into("det_c.db", 8);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
  EXPECT_NE(a.second, c.second);
}

// ResourceLimits::threads: the robots' scans on several threads, nearest frontier's robots
// choosing at once and the records written beside the steps must not change a bit of what is
// recorded (nor the trial id: it is not configuration). Every strategy with the true pose, and
// nearest frontier with the EKF on more threads than robots too, and with the grid's submaps
// anchored to the EKF's landmarks.
TEST(Trial, TheThreadCountDoesNotChangeWhatIsRecorded) {
  const Scenario scenario = load_scenario("blocks");
  struct Case {
    std::string planner, slam;
    std::vector<int> threads;
    int max_steps;
    std::string anchoring = "none";
  };
  std::vector<Case> cases{{"nearest-frontier", "ekf", {1, 2, 3, 8}, 300}, {"nearest-frontier", "ekf", {1, 2}, 300, "landmarks"}};
  for (const std::string planner : {"nearest-frontier", "cost-utility", "reactive", "coordinated", "market",
                                    "integrated", "hybrid"})
    cases.push_back({planner, "none", {1, 2}, 800});
  for (const Case& k : cases) {
    TrialConfig config = small_config(5, 3);
    apply_scenario_defaults(config, scenario);
    config.planner.name = k.planner;
    config.slam.backend = k.slam;
    config.simulation.max_steps = k.max_steps;
    config.grid.anchoring = k.anchoring;
    std::vector<std::string> digests;
    std::string trial_id;
    for (int threads : k.threads) {
      const fs::path db =
          temp_db("threads_" + k.planner + "_" + k.slam + "_" + k.anchoring + "_" + std::to_string(threads) + ".db");
      auto store = Store::open(db.string(), OpenMode::kReadWrite);
      auto recorder = store->make_recorder();
      ResourceLimits limits;
      limits.threads = threads;
      Trial trial(scenario, config, limits);
      const TrialResult r = trial.run(recorder.get());
      ASSERT_EQ(r.status, "finished") << k.planner << " " << r.reason;
      if (trial_id.empty()) trial_id = trial.info().trial_id;
      EXPECT_EQ(trial.info().trial_id, trial_id);
      EXPECT_EQ(store->robot_steps(trial_id).size(), static_cast<std::size_t>(5 * r.metrics.steps));
      digests.push_back(store->content_digest(trial_id));
    }
    for (std::size_t i = 1; i < digests.size(); ++i)
      EXPECT_EQ(digests[i], digests[0]) << k.planner << " with " << k.slam << " on " << k.threads[i]
                                        << " threads recorded other bits than on " << k.threads[0];
  }
}

// ResourceLimits::thread_share: a campaign's last trials take the cores the others freed, so the
// threads a trial uses change between its steps; that must not change a bit either.
TEST(Trial, AThreadShareThatChangesBetweenStepsDoesNotChangeWhatIsRecorded) {
  const Scenario scenario = load_scenario("blocks");
  TrialConfig config = small_config(5, 3);
  apply_scenario_defaults(config, scenario);
  config.slam.backend = "ekf";
  config.simulation.max_steps = 300;
  auto run_with = [&](const std::string& name, const ResourceLimits& limits) {
    const fs::path db = temp_db(name);
    auto store = Store::open(db.string(), OpenMode::kReadWrite);
    auto recorder = store->make_recorder();
    Trial trial(scenario, config, limits);
    const TrialResult r = trial.run(recorder.get());
    EXPECT_EQ(r.status, "finished") << r.reason;
    return store->content_digest(trial.info().trial_id);
  };
  const std::string one = run_with("share_one.db", ResourceLimits{});
  ResourceLimits shared;
  shared.threads = 3;
  int asked = 0;
  shared.thread_share = [&asked] { return std::vector<int>{1, 2, 3, 2, 0, 7}[static_cast<std::size_t>(asked++ % 6)]; };
  EXPECT_EQ(run_with("share_changing.db", shared), one);
  EXPECT_GE(asked, config.simulation.max_steps) << "the share is asked before every step";
}

TEST(Trial, TrialIdDependsOnScenarioContentAndConfiguration) {
  const Scenario small = load_scenario("small");
  const Scenario blocks = load_scenario("blocks");
  TrialConfig c;
  EXPECT_EQ(make_trial_id(small, c), make_trial_id(small, c));
  EXPECT_NE(make_trial_id(small, c), make_trial_id(blocks, c));
  TrialConfig d = c;
  d.laser.beams = 299;
  EXPECT_NE(make_trial_id(small, c), make_trial_id(small, d));
  EXPECT_EQ(make_trial_id(small, c).size(), 16u);
}

TEST(Trial, StepCapEndsATrialThatNeverFinishes) {
  const Scenario scenario = load_scenario("small");
  TrialConfig c = small_config(1, 1);
  c.simulation.max_steps = 25;
  const TrialResult r = run_trial(scenario, c);
  EXPECT_EQ(r.status, "finished");
  EXPECT_EQ(r.termination, "step_cap");
  EXPECT_EQ(r.metrics.steps, 25);
  EXPECT_LT(r.metrics.explored_fraction, 0.95);
}

// stands still; says it waits for a retry until `until` s (Planner::awaits_retry)
class WaitingPlanner : public Planner {
 public:
  explicit WaitingPlanner(double until) : until_(until) {}
  void plan(const TeamView&, Comms&, std::vector<RobotDirective>& directives, std::vector<Event>&) override {
    for (RobotDirective& d : directives) d = RobotDirective{};
  }
  bool finished() const override { return false; }
  bool awaits_retry(double time) const override { return time < until_; }

 private:
  double until_;
};

// the stuck detector ends a team that stands still for simulation.stuck_time, but not while the
// planner waits for a retry it has set a time for: its window starts again after the wait
TEST(Trial, TheStuckDetectorDoesNotCountAWaitForARetry) {
  const Scenario scenario = load_scenario("small");
  auto end_time = [&](double wait_until) {
    register_planner({"test-waiting", "stands still, waiting for a retry (test)",
                      [wait_until](const TrialConfig&) { return std::make_unique<WaitingPlanner>(wait_until); }});
    TrialConfig c = small_config(2, 1);
    c.planner.name = "test-waiting";
    c.simulation.stuck_time = 100.0;
    const TrialResult r = run_trial(scenario, c);
    EXPECT_EQ(r.termination, "stuck") << r.reason;
    return r.metrics.exploration_time_s;
  };
  EXPECT_NEAR(end_time(0.0), 100.0, 0.51);
  EXPECT_NEAR(end_time(250.0), 350.0, 0.51);
}

TEST(Trial, BadConfigurationIsRefusedBeforeAnyStep) {
  const Scenario scenario = load_scenario("small");
  TrialConfig c;
  c.robots = 9;  // small has fewer fixed starts
  EXPECT_THROW(Trial(scenario, c), InputError);
  c = TrialConfig{};
  c.laser.beams = 0;
  EXPECT_THROW(Trial(scenario, c), InputError);
}

}  // namespace
}  // namespace explora
