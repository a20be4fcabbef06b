// Coordinated (reference 2.4): a robot scores each reachable frontier representative a by
// U(a)/N - lambda C(a), U(a) = N - sum over the other robots' goals t_r closer than d_l of
// (1 - d(a, t_r)/d_l) (the original tool's decreasing influence; the seed's eq. 10 as printed
// grows with distance, a typo). Goals are learnt from the DEST messages each robot broadcasts
// whenever it plans. Option `sequential`: Burgard et al.'s team assignment, target by target,
// each assigned target lowering the utility of those around it by the same 1 - d/d_l.
#include <algorithm>
#include <cmath>
#include <limits>

#include "explora/deliberative_planner.h"
#include "explora/planners/coordinated.h"
#include "planners/builtin.h"

namespace explora {

void CoordinatedConfig::validate(Validator& check) const {
  check.gt("influence_radius", influence_radius, 0.0);
  check.ge("cost_weight", cost_weight, 0.0);
  check.one_of("assignment", assignment, {"greedy", "sequential"});
}

namespace {

class CoordinatedPlanner final : public DeliberativePlanner {
 public:
  explicit CoordinatedPlanner(const TrialConfig& config)
      : DeliberativePlanner(config),
        coordinated_(this->config().planner.settings<CoordinatedConfig>()),
        n_(config.robots),
        known_goal_(static_cast<std::size_t>(n_ * n_)),
        goal_(static_cast<std::size_t>(n_)),
        conflict_(static_cast<std::size_t>(n_), 0) {}

 protected:
  void receive(int robot, const Message& m, const TeamView& /*view*/) override {
    if (m.type != "DEST" || m.values.size() < 2 || m.from < 0 || m.from >= n_) return;
    const Eigen::Vector2d t(m.values[0], m.values[1]);
    known_goal_[index(robot, m.from)] = t;
    const CoordinatedConfig& cc = coordinated_;
    // the lower-numbered robot keeps its goal, so a clash is resolved in one exchange
    if (cc.replan_on_conflict && m.from < robot && goal_[robot] &&
        (*goal_[robot] - t).norm() < cc.influence_radius)
      conflict_[robot] = 1;
  }

  void before_planning(const TeamView& view, Comms& /*comms*/, std::vector<int>& replanning,
                       std::vector<Event>& events) override {
    if (sequential()) {
      // the team is assigned as a whole whenever one of its robots replans
      if (!replanning.empty()) {
        replanning.clear();
        for (int r = 0; r < n_; ++r) replanning.push_back(r);
      }
      return;
    }
    for (int r = 0; r < n_; ++r)
      if (conflict_[r]) {
        replanning.push_back(r);
        conflict_[r] = 0;
        events.push_back(make_event(view.step, r, "CONFLICT", {{"goal", {goal_[r]->x(), goal_[r]->y()}}}));
      }
  }

  std::optional<Choice> choose_goal(PlanContext& ctx) override {
    std::optional<Choice> choice = sequential() ? assigned_goal(ctx) : greedy_goal(ctx);
    if (!choice) return choice;
    const Eigen::Vector2d g = ctx.view.grid->geometry().cell_center(choice->goal_cell);
    goal_[ctx.robot] = g;
    conflict_[ctx.robot] = 0;
    ctx.comms.send({ctx.robot, -1, "DEST", {g.x(), g.y()}, ctx.view.step});
    return choice;
  }

 private:
  bool sequential() const { return coordinated_.assignment == "sequential"; }
  std::size_t index(int robot, int other) const { return static_cast<std::size_t>(robot * n_ + other); }

  // P(d) of Burgard et al.: 1 - d/d_l within d_l, else 0
  double influence(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const double dl = coordinated_.influence_radius;
    const double d = (a - b).norm();
    return d < dl ? 1.0 - d / dl : 0.0;
  }

  std::optional<Choice> greedy_goal(PlanContext& ctx) {
    if (ctx.clusters.empty()) return std::nullopt;
    const GridGeometry& geo = ctx.view.grid->geometry();
    const double w = coordinated_.cost_weight;
    const auto& mask = representative_mask(ctx.clusters, geo.size());
    ctx.cost_map.compute(*ctx.view.grid, ctx.robot_cell, config().planner.path_cost, mask, 0);
    const double max_cost = ctx.cost_map.max_target_cost();
    const auto& targets = ctx.cost_map.settled_targets();
    std::optional<Choice> best;
    for (int target : targets) {
      if (target == ctx.robot_cell && targets.size() > 1) continue;
      const Eigen::Vector2d a = geo.cell_center(target);
      double penalty = 0.0;
      for (int s = 0; s < n_; ++s)
        if (s != ctx.robot && known_goal_[index(ctx.robot, s)]) penalty += influence(a, *known_goal_[index(ctx.robot, s)]);
      const double utility = (n_ - penalty) / n_;
      const double path_cost = ctx.cost_map.cost(target);
      const double cost = max_cost > 0.0 ? path_cost / max_cost : 0.0;
      const double score = utility - w * cost;
      if (!best || score > best->score)
        best = Choice{target, score, {{"utility", utility}, {"cost", cost}, {"penalty", penalty}, {"path_cost", path_cost}}};
    }
    return best;
  }

  // Burgard's sequential assignment, once per step for the whole team, then read per robot
  std::optional<Choice> assigned_goal(PlanContext& ctx) {
    const GridGeometry& geo = ctx.view.grid->geometry();
    const auto& mask = representative_mask(ctx.clusters, geo.size());
    if (assigned_step_ != ctx.view.step) {
      assigned_step_ = ctx.view.step;
      assign_team(ctx, mask);
    }
    const Assignment& a = assignment_[static_cast<std::size_t>(ctx.robot)];
    if (a.target < 0) return std::nullopt;
    // the base follows the path in ctx.cost_map: it must start at this robot
    if (ctx.cost_map.start() != ctx.robot_cell)
      ctx.cost_map.compute(*ctx.view.grid, ctx.robot_cell, config().planner.path_cost, mask, 0);
    const int cell = ctx.clusters[static_cast<std::size_t>(a.target)].representative;
    if (!ctx.cost_map.reachable(cell)) return std::nullopt;
    return Choice{cell, a.score, {{"utility", a.utility}, {"cost", a.cost}, {"order", a.order}}};
  }

  void assign_team(PlanContext& ctx, const std::vector<std::uint8_t>& mask) {
    const GridGeometry& geo = ctx.view.grid->geometry();
    const double w = coordinated_.cost_weight;
    const std::size_t m = ctx.clusters.size();
    constexpr double kInf = std::numeric_limits<double>::infinity();
    // normalised costs C[i][t], infinite where robot i cannot reach target t
    std::vector<std::vector<double>> cost(static_cast<std::size_t>(n_), std::vector<double>(m, kInf));
    for (int i = 0; i < n_; ++i) {
      const Pose2& p = ctx.view.estimate->poses[static_cast<std::size_t>(i)];
      const int cell = geo.clamped_index_at(p.x, p.y);
      ctx.cost_map.compute(*ctx.view.grid, cell, config().planner.path_cost, mask, 0);
      const double max_cost = ctx.cost_map.max_target_cost();
      for (std::size_t t = 0; t < m; ++t) {
        const int rep = ctx.clusters[t].representative;
        if (!ctx.cost_map.reachable(rep) || (rep == cell && m > 1)) continue;
        cost[static_cast<std::size_t>(i)][t] = max_cost > 0.0 ? ctx.cost_map.cost(rep) / max_cost : 0.0;
      }
    }
    std::vector<double> utility(m, 1.0);
    assignment_.assign(static_cast<std::size_t>(n_), Assignment{});
    std::vector<std::uint8_t> done(static_cast<std::size_t>(n_), 0);
    for (int order = 0; order < n_; ++order) {
      // argmax over unassigned robots and their reachable targets; ties to the lower robot, then target
      int bi = -1, bt = -1;
      double best = -kInf;
      for (int i = 0; i < n_; ++i) {
        if (done[static_cast<std::size_t>(i)]) continue;
        for (std::size_t t = 0; t < m; ++t) {
          const double c = cost[static_cast<std::size_t>(i)][t];
          if (c == kInf) continue;
          const double v = utility[t] - w * c;
          if (v > best) { best = v; bi = i; bt = static_cast<int>(t); }
        }
      }
      if (bi < 0) break;  // no unassigned robot reaches any target
      done[static_cast<std::size_t>(bi)] = 1;
      assignment_[static_cast<std::size_t>(bi)] =
          Assignment{bt, best, utility[static_cast<std::size_t>(bt)], cost[static_cast<std::size_t>(bi)][static_cast<std::size_t>(bt)], order};
      const Eigen::Vector2d at = geo.cell_center(ctx.clusters[static_cast<std::size_t>(bt)].representative);
      for (std::size_t t = 0; t < m; ++t) utility[t] -= influence(at, geo.cell_center(ctx.clusters[t].representative));
    }
  }

  struct Assignment {
    int target = -1;  // index into the step's clusters
    double score = 0.0, utility = 0.0, cost = 0.0;
    int order = -1;   // position in the sequential assignment
  };

  const CoordinatedConfig& coordinated_;  // planner.coordinated.*, looked up once (read per candidate)
  int n_;
  std::vector<std::optional<Eigen::Vector2d>> known_goal_;  // [robot * n + other]: other's last DEST
  std::vector<std::optional<Eigen::Vector2d>> goal_;        // each robot's own current goal
  std::vector<std::uint8_t> conflict_;
  int assigned_step_ = -1;
  std::vector<Assignment> assignment_;
};

}  // namespace

PlannerRegistration coordinated_registration() {
  return {"coordinated",
          "lowest normalised path cost, repelled by the other robots' broadcast goals within d_l "
          "(Burgard-style decreasing influence; option: sequential team assignment); reference 2.4",
          [](const TrialConfig& config) { return std::make_unique<CoordinatedPlanner>(config); },
          {},
          "coordinated",
          std::make_shared<SettingsOf<CoordinatedConfig>>()};
}

}  // namespace explora
