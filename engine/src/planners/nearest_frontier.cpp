// Nearest frontier (Yamauchi; reference 2.1): the frontier-cluster representative with the
// lowest Dijkstra cost from the robot. No coordination: two robots may pick the same frontier.
#include "explora/deliberative_planner.h"
#include "planners/builtin.h"

namespace explora {
namespace {

class NearestFrontierPlanner final : public DeliberativePlanner {
 public:
  using DeliberativePlanner::DeliberativePlanner;

 protected:
  bool chooses_independently() const override { return true; }  // the nearest, whatever the others take

  std::optional<Choice> choose_goal(PlanContext& ctx) override {
    if (ctx.clusters.empty()) return std::nullopt;
    const auto& mask = representative_mask(ctx.clusters, ctx.view.grid->geometry().size());
    // the search stops at the first representative it settles: that one is the nearest
    ctx.cost_map.compute(*ctx.view.grid, ctx.robot_cell, config().planner.path_cost, mask, 1);
    if (ctx.cost_map.settled_targets().empty()) return std::nullopt;
    const int goal = ctx.cost_map.settled_targets().front();
    return Choice{goal, ctx.cost_map.cost(goal), {{"cost", ctx.cost_map.cost(goal)}}};
  }
};

}  // namespace

PlannerRegistration nearest_frontier_registration() {
  return {"nearest-frontier", "go to the nearest reachable frontier cluster (Yamauchi 1997); reference 2.1",
          [](const TrialConfig& config) { return std::make_unique<NearestFrontierPlanner>(config); }};
}

}  // namespace explora
