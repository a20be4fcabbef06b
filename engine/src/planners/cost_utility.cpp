// Cost-utility (reference 2.2): the reachable frontier-cluster representative of highest
// B(a) = w_U U(a) - lambda C(a), U(a) the visible unknown area around a (ray cast over the
// estimated grid) over pi r^2, C(a) = L(a) / max L over every reachable representative.
#include "explora/deliberative_planner.h"
#include "explora/planners/cost_utility.h"
#include "planners/builtin.h"
#include "planners/visible_utility.h"

namespace explora {

void CostUtilityConfig::validate(Validator& check) const {
  check.ge("utility_weight", utility_weight, 0.0);
  check.ge("cost_weight", cost_weight, 0.0);
  check.gt("utility_radius", utility_radius, 0.0);
}

namespace {

class CostUtilityPlanner final : public DeliberativePlanner {
 public:
  using DeliberativePlanner::DeliberativePlanner;

 protected:
  // the goal's score reads the grid, the robot's own pose and the map, never another's choice
  bool chooses_independently() const override { return true; }

  std::optional<Choice> choose_goal(PlanContext& ctx) override {
    if (ctx.clusters.empty()) return std::nullopt;
    const CostUtilityConfig& cu = config().planner.settings<CostUtilityConfig>();
    const OccupancyGrid& grid = *ctx.view.grid;
    const auto& mask = representative_mask(ctx.clusters, grid.geometry().size());
    // every reachable target is needed for max L (seed eq. 4), so the search settles them all
    ctx.cost_map.compute(grid, ctx.robot_cell, config().planner.path_cost, mask, 0);
    const double max_cost = ctx.cost_map.max_target_cost();
    std::optional<Choice> best;
    const auto& targets = ctx.cost_map.settled_targets();
    for (int target : targets) {
      // only the robot's own cell is skipped, unless it is the only target (the original's &&
      // skipped every target sharing a row or a column with the robot)
      if (target == ctx.robot_cell && targets.size() > 1) continue;
      const double utility = visible_unknown_utility(visible_region(ctx), grid, target, cu.utility_radius);
      const double path_cost = ctx.cost_map.cost(target);
      const double cost = max_cost > 0.0 ? path_cost / max_cost : 0.0;
      const double score = cu.utility_weight * utility - cu.cost_weight * cost;
      // ties go to the earlier settled, i.e. the cheaper, target
      if (!best || score > best->score)
        best = Choice{target, score, {{"utility", utility}, {"cost", cost}, {"path_cost", path_cost}, {"max_path_cost", max_cost}}};
    }
    return best;
  }
};

}  // namespace

PlannerRegistration cost_utility_registration() {
  return {"cost-utility",
          "highest visible unknown area minus weighted normalised path cost (Gonzalez-Banos & Latombe style); "
          "reference 2.2",
          [](const TrialConfig& config) { return std::make_unique<CostUtilityPlanner>(config); },
          {},
          "cost_utility",
          std::make_shared<SettingsOf<CostUtilityConfig>>()};
}

}  // namespace explora
