#include "explora/report/dataset.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "explora/error.h"
#include "explora/store.h"
#include "support/raw_sql.h"
#include "support/files.h"

namespace explora::report {
namespace {

using testing::TempDir;

namespace fs = std::filesystem;
using Path = std::vector<std::pair<double, double>>;

TEST(Overlap, SameLineSameTimeCountsOnlyEarlierPoints) {
  Path a, b;
  for (int k = 0; k <= 10; ++k) a.push_back({k, 0}), b.push_back({k, 0});
  // side by side: the other robot's earlier points are 1 m behind
  EXPECT_DOUBLE_EQ(overlap_fraction({a, b}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(overlap_fraction({a, b}, 1.5), 1.0);
}

TEST(Overlap, RobotsCrossingHalfway) {
  Path a, b;
  for (int k = 0; k <= 10; ++k) a.push_back({k, 0}), b.push_back({10 - k, 0});
  // robot 1 at 10 - k is within 0.5 m of robot 0's points 0..k-1 from k = 6 on: 5 of its 10 unit
  // segments, and the same for robot 0
  EXPECT_DOUBLE_EQ(overlap_fraction({a, b}, 0.5), 0.5);
  Path far;
  for (int k = 0; k <= 10; ++k) far.push_back({k, 50});
  EXPECT_DOUBLE_EQ(overlap_fraction({a, far}, 6.0), 0.0);
  EXPECT_TRUE(std::isnan(overlap_fraction({a}, 6.0)));  // one robot: no overlap to speak of
}

void record(Store& store, const std::string& id, const std::string& status, const std::vector<double>& explored,
            bool finish = true) {
  TrialInfo info;
  info.trial_id = id;
  info.scenario_name = "small";
  info.scenario_hash = "0000000000000000";
  info.planner = "nearest-frontier";
  info.slam = "none";
  info.robots = 2;
  info.seed = 3;
  info.config_json = R"({"laser": {"range_max": 1.5}})";
  info.code_version = "0.1.0+g0123456789ab";
  info.start_poses.assign(2, Pose2{});
  auto rec = store.make_recorder();
  rec->begin(info);
  for (std::size_t k = 0; k < explored.size(); ++k) {
    StepRecord s;
    s.team.step = static_cast<int>(k);
    s.team.time = 0.5 * static_cast<double>(k + 1);
    s.team.explored_fraction = explored[k];
    // robot 0 walks along x; robot 1 follows one step behind on the same line
    s.robots.resize(2);
    s.robots[0].true_pose = {static_cast<double>(k), 0, 0};
    s.robots[1].true_pose = {static_cast<double>(k) - 1.0, 0, 0};
    rec->record_step(s);
  }
  if (!finish) return;
  TrialResult r;
  r.status = status;
  r.termination = status == "finished" ? "done" : "error";
  r.reason = status == "finished" ? "explored" : "diverged";
  r.metrics.exploration_time_s = 0.5 * static_cast<double>(explored.size());
  r.metrics.explored_fraction = explored.empty() ? 0 : explored.back();
  rec->finish(r);
}

TEST(Dataset, ReadsMetricsThresholdsAndOverlapFromStores) {
  const TempDir dir("explora_dataset");
  const std::string db1 = (dir.path / "one.db").string(), db2 = (dir.path / "two.db").string();
  {
    auto store = Store::open(db1, OpenMode::kReadWrite);
    record(*store, "b000000000000001", "finished", {0.5, 0.8, 0.92, 0.95, 0.995});
    record(*store, "b000000000000002", "failed", {0.3});
    record(*store, "b000000000000003", "finished", {0.2}, /*finish=*/false);  // left running
  }
  {
    auto store = Store::open(db2, OpenMode::kReadWrite);
    record(*store, "b000000000000001", "finished", {0.5, 0.8, 0.92, 0.95, 0.995});  // same id again
    record(*store, "b000000000000004", "finished", {0.5, 0.6});
  }
  // a metrics_json written by an older build, without most keys
  ASSERT_EQ(testing::execute_sql(db2,
                                 "UPDATE trials SET metrics_json = '{\"status\":\"finished\",\"exploration_time_s\":7.5}', "
                                 "code_version = '0.0.9' WHERE trial_id = 'b000000000000004'"),
            SQLITE_OK);

  const Dataset data = load_dataset({db1, db2});
  ASSERT_EQ(data.trials.size(), 3u);
  EXPECT_EQ(data.running_skipped, 1);
  EXPECT_EQ(data.duplicates_skipped, 1);
  EXPECT_EQ(data.code_versions, (std::map<std::string, int>{{"0.0.9", 1}, {"0.1.0+g0123456789ab", 2}}));
  EXPECT_EQ(describe_code_versions(data),
            "Recorded by 2 builds: explora 0.0.9 (1 trial), explora 0.1.0+g0123456789ab (2 trials). A code change "
            "between them can move results that the tables set side by side.");
  const TrialRow& a = data.trials[0];
  EXPECT_EQ(a.trial_id, "b000000000000001");
  EXPECT_EQ(a.source, db1);
  EXPECT_TRUE(a.completed());
  EXPECT_DOUBLE_EQ(a.exploration_time_s, 2.5);
  EXPECT_DOUBLE_EQ(a.explored_fraction, 0.995);
  EXPECT_DOUBLE_EQ(a.time_to_90_s, 1.5);  // third step, 0.92
  EXPECT_DOUBLE_EQ(a.time_to_99_s, 2.5);
  EXPECT_TRUE(std::isnan(a.map_error_rms_m));  // slam none: null in metrics_json, absent here
  EXPECT_EQ(a.explored_curve.size(), 5u);
  // robot 1 walks where robot 0 was one step earlier: all of its path is within the laser range
  // (1.5 m, from the configuration) of robot 0's earlier points, while robot 0 is 2 m ahead of
  // robot 1's earlier points: half the team's path (the default 6 m range would give all of it)
  EXPECT_DOUBLE_EQ(a.overlap_fraction, 0.5);
  const TrialRow& failed = data.trials[1];
  EXPECT_EQ(failed.status, "failed");
  EXPECT_FALSE(failed.completed());
  EXPECT_EQ(failed.reason, "diverged");
  EXPECT_TRUE(std::isnan(failed.time_to_90_s));
  const TrialRow& old = data.trials[2];
  EXPECT_EQ(old.source, db2);
  EXPECT_DOUBLE_EQ(old.exploration_time_s, 7.5);
  EXPECT_TRUE(std::isnan(old.explored_fraction));  // missing key: absent, not zero
  EXPECT_TRUE(std::isnan(old.path_length_m));
  EXPECT_TRUE(std::isnan(old.nees_in_bounds_fraction));
}

TEST(Dataset, RefusesAFileThatIsNotAStore) {
  const TempDir dir("explora_dataset");
  const fs::path bogus = dir.path / "bogus.db";
  { std::ofstream(bogus) << "not sqlite"; }
  EXPECT_THROW(load_dataset({bogus.string()}), InputError);
}

}  // namespace
}  // namespace explora::report
