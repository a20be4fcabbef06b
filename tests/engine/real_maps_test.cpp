// The bundled map scenarios (scenarios/maps/) over the real maps in ../shared/data: a 3-robot
// nearest-frontier trial on each explores at least 90 % of the reachable free space within the
// step cap, and a team on the whole Willow floor starts where it can leave. Skipped, saying why, where the data folder is absent; failed under CI=true.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "explora/config.h"
#include "explora/scenario.h"
#include "explora/slam/ekf.h"
#include "explora/trial.h"
#include "support/shared_data.h"

namespace fs = std::filesystem;
using namespace explora;

namespace {

Scenario bundled_map(const char* scenario_name) {
  return load_scenario((fs::path(EXPLORA_SOURCE_DIR) / "scenarios" / "maps" / scenario_name).string());
}

// nearest frontier with the true pose, seed 1
TrialConfig map_trial_config(const Scenario& s, int robots) {
  TrialConfig c;
  apply_scenario_defaults(c, s);
  c.robots = robots;
  c.planner.name = "nearest-frontier";
  c.slam.backend = "none";
  c.seed = 1;
  return c;
}

void explore(const char* scenario_name, const char* data_dir) {
  const fs::path data = explora::testing::shared_data_dir() / data_dir;
  EXPLORA_REQUIRE_SHARED_DATA(fs::is_directory(data), "real map folder not found at " << data.string());
  const Scenario s = bundled_map(scenario_name);
  ASSERT_TRUE(s.map);
  const TrialConfig c = map_trial_config(s, 3);
  const auto t0 = std::chrono::steady_clock::now();
  const TrialResult r = run_trial(s, c);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %s (%s), %d steps, explored %.3f, %.1f s wall\n", scenario_name, r.status.c_str(),
              r.termination.c_str(), r.metrics.steps, r.metrics.explored_fraction, wall);
  EXPECT_EQ(r.status, "finished") << r.reason;
  EXPECT_GE(r.metrics.explored_fraction, 0.90) << r.termination << ": " << r.reason;
  EXPECT_NE(r.termination, "step_cap");
}

}  // namespace

TEST(RealMaps, WillowGarageIsExplored) { explore("willow_garage.yaml", "willow_garage"); }
TEST(RealMaps, StataBasementIsExplored) { explore("mit_stata_basement.yaml", "mit_stata_basement"); }
TEST(RealMaps, Building31IsExplored) { explore("mit_building_31.yaml", "mit_building_31"); }

// Issue 18: on the whole floor the grouped start of 5 robots, seed 1, once lay in a room whose
// door the footprint does not pass, and the team ended `done` after 53 s with 1.9 % explored. The
// placement now draws starts where the footprint can reach the largest part of the floor, so the
// first 300 s leave more to explore than the step cap allows here.
TEST(RealMaps, WholeWillowFloorStartsWhereTheTeamCanLeave) {
  const fs::path data = explora::testing::shared_data_dir() / "willow_garage";
  EXPLORA_REQUIRE_SHARED_DATA(fs::is_directory(data), "real map folder not found at " << data.string());
  const Scenario s = bundled_map("willow_garage_full.yaml");
  TrialConfig c = map_trial_config(s, 5);
  c.simulation.max_steps = 600;
  const TrialResult r = run_trial(s, c);
  EXPECT_EQ(r.termination, "step_cap") << r.reason;
  EXPECT_GE(r.metrics.explored_fraction, 0.1);
}

// Issue 18, item 2: bumper contacts are drawn at the estimated pose. On the whole floor with the
// EKF's linearised landmark start and the 3 m start depth of before 2026-12-25 (cost-utility, 3
// robots, seed 10) robot 1 bumps four times by the lab's door in its first 60 s with its estimate
// 0.07-0.13 m off, and the marks, which the laser cannot clear, narrow the door below the
// footprint's passage: the team ended `done` at 92.5 s with 6.7 % explored. Released before that
// end (grid.release_contacts), the marks that the laser reads free go back to it and the team
// leaves the lab. The control run without the release shows the case still happens; if a change
// elsewhere moves the trajectory so that it does not, this test has lost its case and needs
// another, not a looser bound.
TEST(RealMaps, ContactsDrawnAtADriftedPoseDoNotSealTheStartRoom) {
  const fs::path data = explora::testing::shared_data_dir() / "willow_garage";
  EXPLORA_REQUIRE_SHARED_DATA(fs::is_directory(data), "real map folder not found at " << data.string());
  const Scenario s = bundled_map("willow_garage_full.yaml");
  TrialConfig c = map_trial_config(s, 3);
  c.planner.name = "cost-utility";
  c.slam.backend = "ekf";
  c.slam.settings<EkfConfig>().landmark_init = "linear";
  c.slam.settings<EkfConfig>().new_landmark_max_depth = 3.0;
  c.seed = 10;
  c.simulation.max_steps = 600;  // 300 s
  TrialConfig sealed = c;
  sealed.grid.release_contacts = false;
  const TrialResult without = run_trial(s, sealed);
  ASSERT_EQ(without.termination, "done") << "the case no longer happens: " << without.reason;
  ASSERT_LT(without.metrics.explored_fraction, 0.1) << "the case no longer happens";
  const TrialResult with = run_trial(s, c);
  EXPECT_EQ(with.termination, "step_cap") << with.reason;
  EXPECT_GT(with.metrics.explored_fraction, 2 * without.metrics.explored_fraction);
}
