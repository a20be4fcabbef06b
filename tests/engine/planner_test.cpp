// The strategy registry: built-ins are listed, and a strategy registered from outside the
// library runs a trial like a built-in one.
#include "explora/planner.h"

#include <gtest/gtest.h>

#include "explora/deliberative_planner.h"
#include "explora/trial.h"

namespace explora {
namespace {

TEST(PlannerRegistry, ListsTheBuiltInStrategies) {
  bool nearest = false;
  for (const auto& p : planners()) {
    nearest = nearest || p.name == "nearest-frontier";
    EXPECT_FALSE(p.description.empty());
  }
  EXPECT_TRUE(nearest);
  TrialConfig c;
  c.planner.name = "no-such";
  EXPECT_THROW(make_planner(c), InputError);
}

// the farthest representative instead of the nearest: a strategy defined here, outside the library
class FarthestFrontier final : public DeliberativePlanner {
 public:
  using DeliberativePlanner::DeliberativePlanner;
  int plans = 0;

 protected:
  std::optional<Choice> choose_goal(PlanContext& ctx) override {
    const auto& mask = representative_mask(ctx.clusters, ctx.view.grid->geometry().size());
    ctx.cost_map.compute(*ctx.view.grid, ctx.robot_cell, config().planner.path_cost, mask, 0);
    if (ctx.cost_map.settled_targets().empty()) return std::nullopt;
    ++plans;
    const int goal = ctx.cost_map.settled_targets().back();
    return Choice{goal, ctx.cost_map.cost(goal), {}};
  }
};

TEST(PlannerRegistry, AnOutsideStrategyRunsATrial) {
  int built = 0;
  register_planner({"test-farthest", "farthest frontier (test)", [&built](const TrialConfig& c) {
                      ++built;
                      return std::make_unique<FarthestFrontier>(c);
                    }});
  TrialConfig c;
  c.planner.name = "test-farthest";
  c.simulation.max_steps = 400;
  const Scenario scenario = load_scenario("small");
  const TrialResult r = run_trial(scenario, c);
  EXPECT_EQ(built, 1);
  EXPECT_EQ(r.status, "finished") << r.reason;
  EXPECT_GT(r.metrics.explored_fraction, 0.3);
}

}  // namespace
}  // namespace explora
