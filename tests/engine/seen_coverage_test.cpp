// What the robots saw from their true poses, measured apart from the grid they drew.
#include "explora/seen_coverage.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "explora/error.h"
#include "explora/store.h"
#include "explora/trial.h"
#include "support/files.h"

namespace explora {
namespace {

using testing::temp_db;

TrialConfig coverage_config(const std::string& slam, std::uint64_t seed) {
  TrialConfig c;
  c.robots = 2;
  c.seed = seed;
  c.slam.backend = slam;
  return c;
}

std::string record(const Scenario& scenario, const TrialConfig& config, Store& store) {
  auto recorder = store.make_recorder();
  Trial trial(scenario, config);
  const TrialResult r = trial.run(recorder.get());
  EXPECT_EQ(r.status, "finished") << r.reason;
  return trial.info().trial_id;
}

TEST(SeenCoverage, WithTheTruePoseItIsTheExploredFractionBarTheLasersNoise) {
  const Scenario scenario = load_scenario("small");
  auto store = Store::open(temp_db("seen_none.db").string(), OpenMode::kReadWrite);
  const TrialConfig config = coverage_config("none", 4);
  const std::string id = record(scenario, config, *store);
  const double explored = store->trial(id)->result().metrics.explored_fraction;
  const SeenCoverage seen = seen_coverage(*store, id);
  EXPECT_NEAR(seen.seen_fraction, explored, 0.005);
  EXPECT_GT(seen.reachable_cells, 1000);
  EXPECT_EQ(seen.poses, 2 + static_cast<long>(store->robot_steps(id).size()));

  // the start poses alone see part of it; every pose sees more
  const SeenCoverage start = seen_coverage(scenario, config, store->start_poses(id), {});
  EXPECT_GT(start.seen_fraction, 0.0);
  EXPECT_LT(start.seen_fraction, 0.5 * seen.seen_fraction);
  EXPECT_EQ(start.reachable_cells, seen.reachable_cells);
}

TEST(SeenCoverage, OfARecordedTrialItReadsTheTruePosesInTimeOrder) {
  const Scenario scenario = load_scenario("small");
  auto store = Store::open(temp_db("seen_ekf.db").string(), OpenMode::kReadWrite);
  const TrialConfig config = coverage_config("ekf", 4);
  const std::string id = record(scenario, config, *store);
  const SeenCoverage seen = seen_coverage(*store, id);
  std::vector<std::vector<Pose2>> truth(2), first_tenth(2);
  for (const StoredRobotStep& s : store->robot_steps(id)) truth[static_cast<std::size_t>(s.robot)].push_back(s.record.true_pose);
  for (int r = 0; r < 2; ++r)
    first_tenth[r].assign(truth[r].begin(), truth[r].begin() + static_cast<long>(truth[r].size() / 10));
  EXPECT_DOUBLE_EQ(seen_coverage(scenario, config, store->start_poses(id), truth).seen_fraction, seen.seen_fraction);
  EXPECT_LT(seen_coverage(scenario, config, store->start_poses(id), first_tenth).seen_fraction, seen.seen_fraction);
  EXPECT_GT(seen.seen_fraction, 0.95) << "two robots drive all of small";
}

TEST(SeenCoverage, AnUnknownTrialIsAnErrorNamingIt) {
  auto store = Store::open(temp_db("seen_empty.db").string(), OpenMode::kReadWrite);
  try {
    seen_coverage(*store, "00000000000000ff");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("00000000000000ff"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace explora
