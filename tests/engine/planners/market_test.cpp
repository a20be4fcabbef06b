// Market (reference 2.5): auctions close after their window, every auctioned frontier ends in
// exactly one robot's list, targets of too little utility are dropped; and whole trials.
#include "explora/planners/market.h"
#include "planners/market_planner.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>

#include "crafted_world.h"

namespace explora {
namespace {

using testing::CraftedTeam;

// robot 0 near frontier A (the pocket, x = 2 m), robot 1 near frontier B (x = 26 m); frontier C
// (the gap at x = 15 m) lies between them
CraftedTeam two_traders(int auction_steps = 5, double min_utility = 0.0011) {
  TrialConfig c;
  c.planner.name = "market";
  c.planner.settings<MarketConfig>().auction_steps = auction_steps;
  c.planner.settings<MarketConfig>().min_utility = min_utility;
  return CraftedTeam(c, testing::crafted_corridor(true), {Pose2{5.0, 6.0, 0.0}, Pose2{23.0, 6.0, 0.0}});
}

const MarketPlanner& market(const CraftedTeam& team) { return dynamic_cast<const MarketPlanner&>(*team.planner); }

Eigen::Vector2d cell_point(const nlohmann::json& p) { return {p[0].get<double>(), p[1].get<double>()}; }

// how many robots' lists hold a target within the match radius of p
int holders(const CraftedTeam& team, const Eigen::Vector2d& p) {
  const GridGeometry& g = team.grid.geometry();
  int n = 0;
  for (int r = 0; r < team.config.robots; ++r) {
    bool held = false;
    for (const MarketTarget& t : market(team).targets(r))
      held = held || (g.cell_center(t.cell) - p).norm() <= team.config.planner.settings<MarketConfig>().match_radius + 1e-9;
    n += held;
  }
  return n;
}

// how many robots' lists hold frontier A (the only targets left of x = 3 m)
int holders_of_a(const CraftedTeam& team) {
  int n = 0;
  for (int r = 0; r < team.config.robots; ++r) {
    bool held = false;
    for (const MarketTarget& t : market(team).targets(r)) held = held || team.grid.geometry().cell_center(t.cell).x() < 3.0;
    n += held;
  }
  return n;
}

TEST(Market, EveryAuctionedFrontierEndsInExactlyOneList) {
  CraftedTeam team = two_traders();
  for (int k = 0; k < 8; ++k) team.step();
  std::vector<Eigen::Vector2d> auctioned;
  for (const Event& e : team.events)
    if (e.type == "AUCTION_OPEN") auctioned.push_back(cell_point(nlohmann::json::parse(e.data_json)["cell"]));
  // each robot takes its best frontier directly and auctions the two others
  ASSERT_EQ(auctioned.size(), 4u);
  int bids = 0, winners = 0;
  for (const Message& m : team.sent) {
    bids += m.type == "BID";
    winners += m.type == "WINNER";
  }
  EXPECT_EQ(bids, 4);  // each robot bids on each of the other's auctions
  EXPECT_EQ(winners, 4);
  for (const Eigen::Vector2d& p : auctioned) EXPECT_EQ(holders(team, p), 1) << p.transpose();
  // the near one goes to the robot beside it: A to robot 0, B to robot 1
  const GridGeometry& g = team.grid.geometry();
  bool a0 = false, b1 = false;
  for (const MarketTarget& t : market(team).targets(0)) a0 = a0 || g.cell_center(t.cell).x() < 3.0;
  for (const MarketTarget& t : market(team).targets(1)) b1 = b1 || g.cell_center(t.cell).x() > 25.0;
  EXPECT_TRUE(a0);
  EXPECT_TRUE(b1);
  // and each robot heads to a target of its own list
  for (int r = 0; r < 2; ++r) {
    bool own = false;
    for (const MarketTarget& t : market(team).targets(r)) own = own || (g.cell_center(t.cell) - team.directives[r].goal).norm() < 1e-9;
    EXPECT_TRUE(own) << "robot " << r;
  }
}

TEST(Market, AuctionsCloseAfterTheirWindow) {
  for (int window : {5, 3}) {
    CraftedTeam team = two_traders(window);
    for (int k = 0; k < window + 3; ++k) team.step();
    int opened = 0, closed = 0;
    for (const Event& e : team.events) {
      if (e.type == "AUCTION_OPEN") {
        ++opened;
        EXPECT_EQ(e.step, 0);
        EXPECT_EQ(nlohmann::json::parse(e.data_json)["closes"].get<int>(), window);
      }
      if (e.type == "AUCTION_CLOSE") {
        ++closed;
        EXPECT_EQ(e.step, window) << "window " << window;
        EXPECT_EQ(nlohmann::json::parse(e.data_json)["bids"].get<int>(), 1);  // the other robot's bid arrived in time
      }
    }
    EXPECT_EQ(opened, 4);
    EXPECT_EQ(closed, opened);
    // nothing stays open
    for (int r = 0; r < 2; ++r)
      for (const MarketTarget& t : market(team).targets(r)) EXPECT_EQ(t.auction_ends, 0);
  }
}

TEST(Market, DropsTargetsOfTooLittleUtility) {
  // the pocket behind A holds about 460 unknown cells, U ~ 0.023: above 0.02 it is no target
  CraftedTeam team = two_traders(5, 0.03);
  for (int k = 0; k < 8; ++k) team.step();
  EXPECT_EQ(holders_of_a(team), 0);
  for (const Event& e : team.events) {
    if (e.type != "AUCTION_OPEN") continue;
    EXPECT_GT(cell_point(nlohmann::json::parse(e.data_json)["cell"]).x(), 3.0);
  }

  // with the default minimum robot 0 holds A; once the pocket is mapped, its next evaluation drops it
  CraftedTeam mapped = two_traders();
  for (int k = 0; k < 8; ++k) mapped.step();
  ASSERT_EQ(holders_of_a(mapped), 1);
  const GridGeometry& g = mapped.grid.geometry();
  for (int y = 45; y <= 75; ++y)
    for (int x = 5; x <= 19; ++x) mapped.grid.set_state(g.index(x, y), CellState::kFree);
  const int period_steps = static_cast<int>(mapped.config.planner.replanning_period / mapped.config.simulation.dt);
  for (int k = 0; k < period_steps + 1; ++k) mapped.step();
  bool dropped = false;
  for (const Event& e : mapped.events)
    dropped = dropped || (e.type == "TARGET_DROP" && nlohmann::json::parse(e.data_json)["reason"] == "low utility" && cell_point(nlohmann::json::parse(e.data_json)["cell"]).x() < 3.0);
  EXPECT_TRUE(dropped);
  EXPECT_EQ(holders_of_a(mapped), 0);
  EXPECT_FALSE(mapped.planner->finished());  // B and C remain
}

TEST(Market, RejectsAnEmptyWindow) {
  TrialConfig c;
  c.planner.settings<MarketConfig>().auction_steps = 0;
  EXPECT_THROW(validate_config(c), InputError);
}

TEST(Market, ExploresSmallAloneAndInATeam) {
  for (const char* slam : {"none", "ekf"})
    for (int robots : {1, 3}) testing::expect_explores_small("market", robots, slam);
}

}  // namespace
}  // namespace explora
