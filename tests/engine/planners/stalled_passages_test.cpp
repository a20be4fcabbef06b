// Stalled passages (explora/stalled_passages.h) and the cost map's closed cells (CostMap::set_closed).
#include "explora/stalled_passages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "explora/cost_map.h"
#include "../hand_made_grid.h"

namespace explora {
namespace {

// a straight path along row y from x0 to x1 (cells)
std::vector<int> row_path(const GridGeometry& g, int y, int x0, int x1) {
  std::vector<int> path;
  for (int x = x0; x <= x1; ++x) path.push_back(g.index(x, y));
  return path;
}

TEST(StalledPassages, ClosesThePlaceAheadOfTheRobotForTheBackOffThenForGood) {
  const GridGeometry g = testing::hand_made_grid(60, 20, CellState::kFree).geometry();
  StalledPassages stalls(0.3, 60.0, 3);
  const std::vector<int> path = row_path(g, 10, 10, 50);
  const Eigen::Vector2d robot = g.cell_center(10, 10);
  EXPECT_EQ(stalls.closed(g, 0.0), nullptr);

  nlohmann::json data = nlohmann::json::object();
  stalls.record(g, path, robot, 100.0, data);
  // the first path cell at least 0.4 m (passage radius and a cell) from the robot: 4 cells on
  ASSERT_TRUE(data.contains("stall"));
  EXPECT_NEAR(data["stall"][0].get<double>(), g.cell_center(14, 10).x(), 1e-9);
  EXPECT_EQ(data["stall_tries"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(data["passage_closed_until_s"].get<double>(), 160.0);
  const std::vector<std::uint8_t>* closed = stalls.closed(g, 120.0);
  ASSERT_NE(closed, nullptr);
  int count = 0;
  for (std::uint8_t c : *closed) count += c;
  EXPECT_EQ(count, 29);  // the cells within 3 cells of the stall's
  EXPECT_TRUE((*closed)[g.index(14, 13)]);
  EXPECT_FALSE((*closed)[g.index(14, 14)]);
  EXPECT_FALSE((*closed)[g.index(10, 10)]);  // not the robot's own cell
  EXPECT_DOUBLE_EQ(stalls.next_reopening(120.0), 160.0);
  EXPECT_EQ(stalls.closed(g, 160.0), nullptr);  // reopened

  // the second failure at the same place (within the passage radius) doubles the back-off ...
  data = nlohmann::json::object();
  stalls.record(g, path, g.cell_center(11, 10), 200.0, data);
  EXPECT_EQ(data["stall_tries"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(data["passage_closed_until_s"].get<double>(), 320.0);
  // ... and the third closes it for good
  data = nlohmann::json::object();
  stalls.record(g, path, robot, 400.0, data);
  EXPECT_EQ(data["stall_tries"].get<int>(), 3);
  EXPECT_TRUE(data.value("passage_closed", false));
  EXPECT_EQ(stalls.closed_for_good(), 1);
  EXPECT_LT(stalls.next_reopening(400.0), 0.0);
  EXPECT_NE(stalls.closed(g, 1e9), nullptr);

  // elsewhere is another place; an empty path records nothing
  data = nlohmann::json::object();
  stalls.record(g, path, g.cell_center(40, 10), 500.0, data);
  EXPECT_EQ(data["stall_tries"].get<int>(), 1);
  data = nlohmann::json::object();
  stalls.record(g, {}, robot, 500.0, data);
  EXPECT_TRUE(data.empty());
}

// closes the place 4 cells along row y from x0 for good (three failures)
void close_for_good(StalledPassages& stalls, const GridGeometry& g, int y, int x0, double time) {
  const std::vector<int> path = row_path(g, y, x0, x0 + 30 < g.width ? x0 + 30 : g.width - 1);
  nlohmann::json data = nlohmann::json::object();
  for (int k = 0; k < 3; ++k) stalls.record(g, path, g.cell_center(x0, y), time + 1000.0 * k, data);
  ASSERT_TRUE(data.value("passage_closed", false));
}

TEST(StalledPassages, APlaceClosedForGoodThatCutsARobotOffReopensOnceWithAsManyTriesAgain) {
  const GridGeometry g = testing::hand_made_grid(100, 20, CellState::kFree).geometry();
  StalledPassages stalls(0.3, 60.0, 3);
  close_for_good(stalls, g, 10, 10, 0.0);  // centred on (14, 10)
  close_for_good(stalls, g, 10, 60, 0.0);  // centred on (64, 10)
  ASSERT_EQ(stalls.closed_for_good(), 2);
  const int generation = stalls.generation();
  // the test says the robot is cut off wherever (14, 10) is closed
  int asked = 0;
  const StalledPassages::CutsOff cuts_off = [&](const std::vector<std::uint8_t>& closed) {
    ++asked;
    return closed[static_cast<std::size_t>(g.index(14, 10))] != 0;
  };
  nlohmann::json reopened = nlohmann::json::array();
  EXPECT_EQ(stalls.reopen_cutting_off(g, 5000.0, cuts_off, reopened), 1);
  EXPECT_EQ(asked, 3);  // both places, then each alone
  ASSERT_EQ(reopened.size(), 1u);
  EXPECT_NEAR(reopened[0]["at"][0].get<double>(), g.cell_center(14, 10).x(), 1e-9);
  EXPECT_DOUBLE_EQ(reopened[0]["until_s"].get<double>(), 5000.0 + 60.0 * 4);  // its last try's back-off
  EXPECT_EQ(stalls.closed_for_good(), 1);
  EXPECT_EQ(stalls.reopened(), 1);
  EXPECT_NE(stalls.generation(), generation);
  EXPECT_DOUBLE_EQ(stalls.next_reopening(5000.0), 5240.0);
  const std::vector<std::uint8_t>* closed = stalls.closed(g, 5240.0);
  ASSERT_NE(closed, nullptr);
  EXPECT_FALSE((*closed)[static_cast<std::size_t>(g.index(14, 10))]);  // open again
  EXPECT_TRUE((*closed)[static_cast<std::size_t>(g.index(64, 10))]);
  // nothing left that cuts it off: nothing reopens, and only the one search is asked
  asked = 0;
  EXPECT_EQ(stalls.reopen_cutting_off(g, 5300.0, cuts_off, reopened), 0);
  EXPECT_EQ(asked, 1);
  // three more tries there, each closing it for the last back-off of the first round (the team
  // must not wait past simulation.stuck_time); the third closes it for good again
  const std::vector<int> path = row_path(g, 10, 10, 40);
  for (int k = 0; k < 3; ++k) {
    nlohmann::json data = nlohmann::json::object();
    stalls.record(g, path, g.cell_center(10, 10), 6000.0 + 2000.0 * k, data);
    EXPECT_EQ(data["stall_tries"].get<int>(), 4 + k);
    EXPECT_TRUE(data.value("reopened_before", false));
    if (k < 2) {
      EXPECT_FALSE(data.contains("passage_closed"));
      EXPECT_DOUBLE_EQ(data["passage_closed_until_s"].get<double>(), 6000.0 + 2000.0 * k + 60.0 * 4);
    } else {
      EXPECT_TRUE(data.value("passage_closed", false));
    }
  }
  EXPECT_EQ(stalls.closed_for_good(), 2);
  // reopened once already, it does not reopen again: the robot is shut in for its team to report
  asked = 0;
  EXPECT_EQ(stalls.reopen_cutting_off(g, 20000.0, cuts_off, reopened), 0);
  EXPECT_EQ(asked, 2);  // both places, then the one reopened before alone
  EXPECT_EQ(stalls.reopened(), 1);
}

TEST(StalledPassages, PlacesThatCutARobotOffOnlyTogetherAllReopen) {
  const GridGeometry g = testing::hand_made_grid(100, 20, CellState::kFree).geometry();
  StalledPassages stalls(0.3, 60.0, 3);
  close_for_good(stalls, g, 10, 10, 0.0);
  close_for_good(stalls, g, 10, 60, 0.0);
  // two ways home, one through each place: cut off only with both closed
  const StalledPassages::CutsOff cuts_off = [&](const std::vector<std::uint8_t>& closed) {
    return closed[static_cast<std::size_t>(g.index(14, 10))] != 0 && closed[static_cast<std::size_t>(g.index(64, 10))] != 0;
  };
  nlohmann::json reopened = nlohmann::json::array();
  EXPECT_EQ(stalls.reopen_cutting_off(g, 5000.0, cuts_off, reopened), 2);
  EXPECT_EQ(reopened.size(), 2u);
  EXPECT_EQ(stalls.closed_for_good(), 0);
  EXPECT_NE(stalls.closed(g, 5000.0), nullptr);  // for their last tries' back-off
  EXPECT_EQ(stalls.closed(g, 5240.0), nullptr);
  // none closed for good: nothing to ask about
  EXPECT_EQ(stalls.reopen_cutting_off(g, 5001.0, [](const auto&) -> bool { throw std::logic_error("asked"); }, reopened), 0);
}

TEST(CostMap, NoPathEntersAClosedCellUnlessItStartsInOne) {
  // a free corridor 5 cells high; a closed disc across it cuts the far end off
  const OccupancyGrid grid = testing::hand_made_grid(40, 5, CellState::kFree);
  const GridGeometry& g = grid.geometry();
  std::vector<std::uint8_t> closed(static_cast<std::size_t>(g.size()), 0);
  for (int y = 0; y < 5; ++y) closed[static_cast<std::size_t>(g.index(20, y))] = 1;
  CostMap map;
  const PathCostConfig config;
  map.compute(grid, g.index(2, 2), config);
  EXPECT_TRUE(map.reachable(g.index(35, 2)));
  map.set_closed(&closed);
  map.compute(grid, g.index(2, 2), config);
  EXPECT_FALSE(map.reachable(g.index(35, 2)));
  EXPECT_FALSE(map.reachable(g.index(20, 2)));
  EXPECT_TRUE(map.reachable(g.index(19, 2)));
  // a robot standing in a closed cell is not shut in
  map.compute(grid, g.index(20, 2), config);
  EXPECT_TRUE(map.reachable(g.index(35, 2)));
  EXPECT_TRUE(map.reachable(g.index(2, 2)));
  map.set_closed(nullptr);
  map.compute(grid, g.index(2, 2), config);
  EXPECT_TRUE(map.reachable(g.index(35, 2)));
}

}  // namespace
}  // namespace explora
