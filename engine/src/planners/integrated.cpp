// Integrated exploration (reference 2.6, MRXT tec6; Makarenko et al. 2002, reference 3.4): the
// reachable frontier-cluster representative of highest
//   B(a) = w_U U(a)/Umax - lambda_I1 L(a)/Lmax + lambda_I2 Loc(a),
// U the visible unknown area around a (visible_utility.h), L the Dijkstra cost. Loc compares the
// pose covariance the robot would have at a from the mapped landmarks within camera_range alone,
//   P_vv(a) = (sum_i H_v,i^T S_i^-1 H_v,i)^-1,  S_i = H_m P_mm,i H_m^T (+ sigma_R^2 I),
// (heading 0, no field-of-view or occlusion check, as the original), with the robot's current
// covariance P_now, in a sign-safe form: r = sqrt(det P_now / det P_vv(a)) = exp(H_now - H(a)),
// the ratio of the two Gaussian entropies' exponentials, and Loc = r / (1 + r) in [0, 1). The
// original's ratio of negative entropies Loc(a)/Loc_now flips meaning when either entropy changes
// sign (pitfall a); r/(1+r) keeps its order (no landmarks 0 < worse than now < 0.5 = as now <
// better) without ever dividing by a value near 0. One landmark gives a rank-2 information
// matrix (the z row of H_v is 0): det = 0, Loc = 0, as with none (pitfall b). P_mm,i is each
// landmark's own 3x3 block: the team estimate does not export the cross-covariances between
// landmarks, so the joint block of the original is taken block-diagonal. A robot with a zero
// covariance (slam none, or the first steps of the EKF) gets Loc = 0 everywhere: it cannot be
// better localised, and the strategy is then cost-utility with Umax normalisation.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "explora/deliberative_planner.h"
#include "explora/planners/integrated.h"
#include "planners/builtin.h"
#include "planners/visible_utility.h"

namespace explora {

void IntegratedConfig::validate(Validator& check) const {
  check.ge("utility_weight", utility_weight, 0.0);
  check.ge("cost_weight", cost_weight, 0.0);
  check.ge("localisation_weight", localisation_weight, 0.0);
  check.gt("utility_radius", utility_radius, 0.0);
  check.gt("camera_range", camera_range, 0.0);
  check.ge("measurement_sigma", measurement_sigma, 0.0);
  check.ge("goal_hysteresis", goal_hysteresis, 0.0);
}

namespace {

struct Localisability {
  double value = 0.0;      // r / (1 + r)
  double log_ratio = 0.0;  // ln r = H_now - H(a), nats; -inf when either determinant is 0
  int landmarks = 0;       // in range
};

Localisability localisability(const Eigen::Vector2d& a, const TeamEstimate& estimate, const Eigen::Matrix3d& p_now,
                              const IntegratedConfig& config) {
  Localisability out;
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  const double range2 = config.camera_range * config.camera_range;
  // a tiny floor keeps S invertible for landmarks with a zero covariance (ground-truth maps)
  const double noise = config.measurement_sigma * config.measurement_sigma + 1e-12;
  for (const LandmarkEstimate& l : estimate.landmarks) {
    const double dx = l.position.x() - a.x(), dy = l.position.y() - a.y();
    if (dx * dx + dy * dy >= range2) continue;
    ++out.landmarks;
    // heading 0: H_m = I, H_v = [[-1, 0, dy], [0, -1, -dx], [0, 0, 0]] (reference 4.1)
    Eigen::Matrix3d hv;
    hv << -1, 0, dy, 0, -1, -dx, 0, 0, 0;
    Eigen::Matrix3d s = 0.5 * (l.covariance + l.covariance.transpose());
    s.diagonal().array() += noise;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(s);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) continue;
    info += hv.transpose() * ldlt.solve(hv);
  }
  const double det_now = std::max(0.0, p_now.determinant());
  const double det_info = std::max(0.0, info.determinant());
  const double det = det_now * det_info;
  if (!(det > 0.0) || !std::isfinite(det)) {
    out.log_ratio = det > 0.0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    out.value = det > 0.0 ? 1.0 : 0.0;
    return out;
  }
  out.log_ratio = 0.5 * std::log(det);
  const double r = std::exp(std::min(out.log_ratio, 700.0));
  out.value = r / (1.0 + r);
  return out;
}

class IntegratedPlanner final : public DeliberativePlanner {
 public:
  using DeliberativePlanner::DeliberativePlanner;

 protected:
  // the goal's score reads the grid, the robot's own pose and the map, never another's choice
  bool chooses_independently() const override { return true; }

  std::optional<Choice> choose_goal(PlanContext& ctx) override {
    if (ctx.clusters.empty()) return std::nullopt;
    const IntegratedConfig& ic = config().planner.settings<IntegratedConfig>();
    const OccupancyGrid& grid = *ctx.view.grid;
    const GridGeometry& g = grid.geometry();
    const auto& mask = representative_mask(ctx.clusters, g.size());
    // every reachable target is needed for max L (seed eq. 4), so the search settles them all
    ctx.cost_map.compute(grid, ctx.robot_cell, config().planner.path_cost, mask, 0);
    const auto& targets = ctx.cost_map.settled_targets();
    if (targets.empty()) return std::nullopt;
    const double max_cost = ctx.cost_map.max_target_cost();
    const Eigen::Matrix3d& p_now = ctx.view.estimate->pose_covariances[ctx.robot];

    struct Candidate {
      int cell;
      double utility, cost;
      Localisability loc;
    };
    std::vector<Candidate> candidates;
    double max_utility = 0.0;
    for (int target : targets) {
      // only the robot's own cell is skipped, unless it is the only target (the original's &&)
      if (target == ctx.robot_cell && targets.size() > 1) continue;
      Candidate c{target, visible_unknown_utility(visible_region(ctx), grid, target, ic.utility_radius), ctx.cost_map.cost(target),
                  localisability(g.cell_center(target), *ctx.view.estimate, p_now, ic)};
      max_utility = std::max(max_utility, c.utility);
      candidates.push_back(c);
    }
    const auto score_of = [&](const Candidate& c) {
      const double u = max_utility > 0.0 ? c.utility / max_utility : 0.0;
      const double l = max_cost > 0.0 ? c.cost / max_cost : 0.0;
      return ic.utility_weight * u - ic.cost_weight * l + ic.localisation_weight * c.loc.value;
    };
    // the terms are written for the chosen candidate only
    const auto choice = [&](const Candidate& c, double score) {
      return Choice{c.cell, score,
                    {{"utility", c.utility},
                     {"utility_norm", max_utility > 0.0 ? c.utility / max_utility : 0.0},
                     {"cost", c.cost},
                     {"cost_norm", max_cost > 0.0 ? c.cost / max_cost : 0.0},
                     {"loc", c.loc.value},
                     {"loc_log_ratio", std::isfinite(c.loc.log_ratio) ? nlohmann::json(c.loc.log_ratio) : nlohmann::json()},
                     {"landmarks_in_range", c.loc.landmarks},
                     {"candidates", candidates.size()}}};
    };
    if (last_goal_.size() <= static_cast<std::size_t>(ctx.robot)) last_goal_.resize(static_cast<std::size_t>(ctx.robot) + 1, -1);
    int& last_goal = last_goal_[static_cast<std::size_t>(ctx.robot)];
    const Candidate* best = nullptr;
    const Candidate* last = nullptr;
    double best_score = 0.0, last_score = 0.0;
    for (const Candidate& c : candidates) {
      const double score = score_of(c);
      if (c.cell == last_goal) last = &c, last_score = score;
      if (!best || score > best_score) best = &c, best_score = score;
    }
    if (!best) return std::nullopt;
    std::optional<Choice> chosen;
    // the goal last chosen, while still a target and nearly as good (goal_hysteresis)
    if (ic.goal_hysteresis > 0.0 && last && last != best && last_score >= best_score - ic.goal_hysteresis) {
      chosen = choice(*last, last_score);
      chosen->terms["kept_over"] = {{"goal", {g.cell_center(best->cell).x(), g.cell_center(best->cell).y()}},
                                    {"score", best_score}};
    } else {
      chosen = choice(*best, best_score);
    }
    last_goal = chosen->goal_cell;
    return chosen;
  }

 private:
  std::vector<int> last_goal_;  // per robot: the target cell it chose last (-1: none)
};

}  // namespace

PlannerRegistration integrated_registration() {
  return {"integrated",
          "cost-utility plus localisability from the mapped landmarks at the destination (Makarenko 2002); reference 2.6",
          [](const TrialConfig& config) { return std::make_unique<IntegratedPlanner>(config); },
          {},
          "integrated",
          std::make_shared<SettingsOf<IntegratedConfig>>()};
}

}  // namespace explora
