#include "anchored_submaps.h"

#include <gtest/gtest.h>

#include <cmath>

#include "explora/scenario.h"
#include "explora/trial.h"

namespace explora {
namespace {

GridGeometry square_geometry() {
  GridGeometry g;
  g.resolution = 0.1;
  g.width = 100;
  g.height = 100;
  return g;
}

TEST(FitRigid, RecoversARotationAndAShiftExactly) {
  const double angle = 0.3;
  Rigid2 truth;
  truth.c = std::cos(angle);
  truth.s = std::sin(angle);
  truth.tx = 1.5;
  truth.ty = -0.25;
  const std::vector<Eigen::Vector2d> from{{1, 1}, {4, 1}, {2, 5}, {-1, 3}};
  std::vector<Eigen::Vector2d> to;
  for (const auto& p : from) to.push_back(truth.apply(p));
  const Rigid2 t = fit_rigid(from, to, 0.5);
  for (std::size_t i = 0; i < from.size(); ++i) EXPECT_LT((t.apply(from[i]) - to[i]).norm(), 1e-12);
  EXPECT_LT((t.inverse(to[2]) - from[2]).norm(), 1e-12);
}

TEST(FitRigid, PointsTooCloseTogetherFixOnlyTheMeanShift) {
  // two anchors 0.2 m apart cannot say how the submap turned: their mean shift, no rotation
  const std::vector<Eigen::Vector2d> from{{1, 1}, {1.2, 1}}, to{{1.5, 1.1}, {1.5, 1.3}};
  const Rigid2 t = fit_rigid(from, to, 0.5);
  EXPECT_EQ(t.c, 1.0);
  EXPECT_EQ(t.s, 0.0);
  EXPECT_NEAR(t.tx, 0.4, 1e-12);
  EXPECT_NEAR(t.ty, 0.2, 1e-12);
  const Rigid2 none = fit_rigid({}, {}, 0.5);
  EXPECT_EQ(none.tx, 0.0);
  EXPECT_EQ(none.c, 1.0);
}

TEST(FitRigid, ALandmarkOfLittleWeightHardlyMovesTheFit) {
  // a landmark the filter had just started (large variance, small weight) is refined by 1 m; the
  // three it knew well stay: the submap they anchor stays too
  const std::vector<Eigen::Vector2d> from{{0, 0}, {3, 0}, {0, 3}, {3, 3}};
  std::vector<Eigen::Vector2d> to = from;
  to[3].x() += 1.0;
  const Rigid2 weighted = fit_rigid(from, to, 0.5, {1e4, 1e4, 1e4, 1.0});
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LT((weighted.apply(from[i]) - from[i]).norm(), 1e-3);
  const Rigid2 equal = fit_rigid(from, to, 0.5);
  EXPECT_GT((equal.apply(from[0]) - from[0]).norm(), 0.1);
}

// One robot draws a wall, observing three landmarks; its submap closes; the filter then moves
// those landmarks 0.5 m in x (a loop closure, say): the wall moves with them and the cells it
// left become unknown again. Moving them back restores every cell exactly.
TEST(AnchoredSubmaps, ASubmapMovesWithTheLandmarksItsRobotSaw) {
  GridConfig config;
  config.submap_travel = 0.05;
  OccupancyGrid grid(square_geometry(), config);
  AnchoredSubmaps submaps(grid, 1);
  const GridGeometry& g = grid.geometry();
  TeamEstimate estimate;
  estimate.poses = {Pose2{2.0, 5.0, 0.0}};
  estimate.pose_covariances = {Eigen::Matrix3d::Identity()};
  const Eigen::Matrix3d cov = 0.01 * Eigen::Matrix3d::Identity();
  estimate.landmarks = {{7, 7, {3.0, 4.0, 1.0}, cov}, {9, 9, {4.0, 6.0, 1.0}, cov}, {4, 4, {2.0, 6.0, 1.0}, cov}};
  estimate.observed_landmarks = {{7, 9, 4}};
  EXPECT_EQ(submaps.update(estimate, grid), 0);  // the robot's first submap, anchored to what it sees
  // free cells x 20..39 on row 50, the wall at x 40
  std::vector<ScanCell> cells;
  for (int x = 20; x < 40; ++x) cells.push_back({g.index(x, 50), false});
  cells.push_back({g.index(40, 50), true});
  submaps.add_scan(0, cells, grid);
  EXPECT_EQ(grid.state(g.index(40, 50)), CellState::kOccupied);
  EXPECT_EQ(grid.state(g.index(30, 50)), CellState::kFree);
  EXPECT_EQ(grid.known_cells(), 21);

  estimate.observed_landmarks = {{}};
  estimate.poses[0].x += 0.1;  // past submap_travel: the submap closes where it was drawn
  EXPECT_EQ(submaps.update(estimate, grid), 0);
  EXPECT_EQ(submaps.submaps(), 1);
  const std::vector<std::uint8_t> drawn = grid.states();
  const std::vector<std::uint8_t> drawn_percent = grid.percents();
  grid.take_changed();

  for (LandmarkEstimate& l : estimate.landmarks) l.position.x() += 0.5;
  EXPECT_EQ(submaps.update(estimate, grid), 1);
  EXPECT_EQ(grid.state(g.index(45, 50)), CellState::kOccupied);
  EXPECT_EQ(grid.state(g.index(40, 50)), CellState::kFree);
  EXPECT_EQ(grid.state(g.index(25, 50)), CellState::kFree);
  for (int x = 20; x < 25; ++x) EXPECT_EQ(grid.state(g.index(x, 50)), CellState::kUnknown) << x;
  EXPECT_EQ(grid.known_cells(), 21);
  EXPECT_FALSE(grid.take_changed().empty());

  // a shift under half a cell redraws nothing
  for (LandmarkEstimate& l : estimate.landmarks) l.position.x() += 0.04;
  EXPECT_EQ(submaps.update(estimate, grid), 0);
  for (LandmarkEstimate& l : estimate.landmarks) l.position.x() -= 0.54;
  EXPECT_EQ(submaps.update(estimate, grid), 1);
  EXPECT_EQ(grid.states(), drawn);
  EXPECT_EQ(grid.percents(), drawn_percent);
  EXPECT_EQ(submaps.redraws(), 2);
}

TEST(AnchoredSubmaps, ASubmapNoExportedLandmarkAnchorsStaysWhereItWasDrawn) {
  GridConfig config;
  config.submap_travel = 0.05;
  OccupancyGrid grid(square_geometry(), config);
  AnchoredSubmaps submaps(grid, 1);
  TeamEstimate estimate;
  estimate.poses = {Pose2{1.0, 1.0, 0.0}};
  estimate.observed_landmarks = {{3}};  // a landmark the estimate does not export (tentative)
  submaps.update(estimate, grid);
  submaps.add_scan(0, {{grid.geometry().index(10, 10), true}}, grid);
  estimate.poses[0].theta = 1.5;  // past submap_turn
  estimate.observed_landmarks = {{}};
  submaps.update(estimate, grid);
  EXPECT_EQ(submaps.submaps(), 0);
  EXPECT_EQ(grid.state(grid.geometry().index(10, 10)), CellState::kOccupied);
}

// Two robots' submaps over the same cells add their log-odds: a cell one saw free and the other
// occupied follows the sum (clamped), and either one's redraw takes away only its own part.
TEST(AnchoredSubmaps, OverlappingSubmapsAddTheirLogOdds) {
  GridConfig config;
  config.submap_travel = 0.05;
  OccupancyGrid grid(square_geometry(), config);
  AnchoredSubmaps submaps(grid, 2);
  const int cell = grid.geometry().index(50, 50);
  submaps.add_scan(0, {{cell, true}}, grid);  // +0.85
  submaps.add_scan(1, {{cell, false}}, grid);  // -0.4
  EXPECT_EQ(grid.state(cell), CellState::kOccupied);
  submaps.add_scan(1, {{cell, false}}, grid);  // -0.4 again: 0.05 left
  EXPECT_EQ(grid.state(cell), CellState::kOccupied);
  submaps.add_scan(1, {{cell, false}}, grid);
  EXPECT_EQ(grid.state(cell), CellState::kFree);
  EXPECT_EQ(grid.percent(cell), 41);  // p(-0.35) = 0.413
}

// anchoring "landmarks" (the default) applies where it can: the counting model, the true pose and
// the particle filter keep the plain grid, so their trials run as with anchoring "none"
TEST(AnchoredSubmaps, TheCountingModelAndBackEndsWithoutObservedLandmarksKeepThePlainGrid) {
  const Scenario scenario = load_scenario("small");
  struct Case {
    std::string model, slam;
  };
  for (const Case& k : {Case{"counting", "ekf"}, Case{"log-odds", "none"}, Case{"log-odds", "pf"}}) {
    SCOPED_TRACE(k.model + " with " + k.slam);
    std::vector<std::vector<std::uint8_t>> grids;
    std::vector<std::vector<Pose2>> poses;
    for (const char* anchoring : {"none", "landmarks"}) {
      TrialConfig config;
      config.robots = 2;
      config.seed = 3;
      apply_scenario_defaults(config, scenario);
      config.grid.model = k.model;
      config.grid.anchoring = anchoring;
      config.slam.backend = k.slam;
      Trial trial(scenario, config);
      for (int step = 0; step < 150 && trial.step(nullptr);) ++step;
      grids.push_back(trial.grid().states());
      poses.push_back(trial.true_poses());
    }
    EXPECT_EQ(grids[1], grids[0]);
    for (std::size_t r = 0; r < poses[0].size(); ++r) {
      EXPECT_EQ(poses[1][r].x, poses[0][r].x);
      EXPECT_EQ(poses[1][r].y, poses[0][r].y);
    }
  }
}

}  // namespace
}  // namespace explora
