#include "explora/report/group_summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace explora::report {
namespace {

// writes a trial with given results straight through the recorder
void record(Store& store, const std::string& id, const std::string& planner, int robots, double time,
            double explored, const std::string& status) {
  TrialInfo info;
  info.trial_id = id;
  info.scenario_name = "small";
  info.scenario_hash = "0000000000000000";
  info.planner = planner;
  info.slam = "none";
  info.robots = robots;
  info.seed = 1;
  info.config_json = "{}";
  info.start_poses.assign(robots, Pose2{});
  auto rec = store.make_recorder();
  rec->begin(info);
  TrialResult r;
  r.status = status;
  r.termination = status == "finished" ? "done" : "error";
  r.metrics.exploration_time_s = time;
  r.metrics.explored_fraction = explored;
  r.metrics.path_length_total_m = 10.0 * robots;
  rec->finish(r);
}

TEST(GroupSummary, MeansAndSpreadPerGroup) {
  const auto path = std::filesystem::temp_directory_path() / ("explora_groups_" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(path);
  auto store = Store::open(path.string(), OpenMode::kReadWrite);
  record(*store, "a000000000000001", "nearest-frontier", 1, 100, 0.9, "finished");
  record(*store, "a000000000000002", "nearest-frontier", 1, 140, 1.0, "finished");
  record(*store, "a000000000000003", "nearest-frontier", 1, 0, 0, "failed");
  record(*store, "a000000000000004", "nearest-frontier", 3, 50, 0.97, "finished");
  const auto groups = summarize_groups(*store);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].robots, 1);
  EXPECT_EQ(groups[0].trials, 3);
  EXPECT_EQ(groups[0].completed, 2);
  EXPECT_DOUBLE_EQ(groups[0].exploration_time_mean_s, 120.0);
  EXPECT_NEAR(groups[0].exploration_time_std_s, std::sqrt(800.0), 1e-9);  // (20^2 + 20^2) / (2 - 1)
  EXPECT_DOUBLE_EQ(groups[0].explored_fraction_mean, 0.95);
  EXPECT_EQ(groups[1].robots, 3);
  EXPECT_DOUBLE_EQ(groups[1].exploration_time_std_s, 0.0);
  const std::string table = format_group_table(groups);
  EXPECT_NE(table.find("120.0"), std::string::npos) << table;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace explora::report
