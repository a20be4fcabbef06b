#include "explora/render/trial_frames.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "explora/error.h"
#include "explora/frontier.h"
#include "explora/occupancy_grid.h"

namespace explora::render {


std::unique_ptr<TrialFrames> TrialFrames::load(const Store& store, const std::string& trial_id) {
  const SourceLocation where{store.path(), 0, 0};
  std::optional<StoredTrial> trial = store.trial(trial_id);
  if (!trial) throw InputError(where, "trial", trial_id, "no such trial in the database");
  std::unique_ptr<TrialFrames> f(new TrialFrames);
  f->trial_ = std::move(*trial);
  const std::optional<std::string> content = store.scenario_content(trial_id);
  f->scenario_ = parse_scenario(content.value_or(""), store.path() + ": trial " + trial_id + " scenario");
  f->config_ = f->trial_.config();
  f->world_ = std::make_unique<World>(f->scenario_, f->config_.grid.resolution, f->config_.grid.margin);

  const int robots = std::max(f->trial_.robots, 1);
  f->robot_steps_.resize(robots);
  for (StoredRobotStep& s : store.robot_steps(trial_id)) {
    if (s.robot < 0) continue;
    if (s.robot >= static_cast<int>(f->robot_steps_.size())) f->robot_steps_.resize(s.robot + 1);
    f->robot_steps_[s.robot].push_back(std::move(s));
  }
  for (auto& rows : f->robot_steps_) {
    std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
    for (const auto& r : rows) f->steps_.push_back(r.step);
  }
  std::sort(f->steps_.begin(), f->steps_.end());
  f->steps_.erase(std::unique(f->steps_.begin(), f->steps_.end()), f->steps_.end());
  if (f->steps_.empty()) throw InputError(where, "trial", trial_id, "has no recorded robot steps to draw");
  for (const auto& rows : f->robot_steps_) {
    auto& t = f->true_paths_.emplace_back();
    auto& e = f->estimated_paths_.emplace_back();
    for (const auto& r : rows) {
      t.push_back(r.record.true_pose.position());
      e.push_back(r.record.estimated_pose.position());
    }
  }

  f->team_steps_ = store.team_steps(trial_id);
  std::stable_sort(f->team_steps_.begin(), f->team_steps_.end(),
                   [](const auto& a, const auto& b) { return a.record.step < b.record.step; });

  f->plans_.resize(f->robot_steps_.size());
  for (const StoredEvent& e : store.events(trial_id)) {
    if (e.type != "PLAN" || e.robot < 0 || e.robot >= static_cast<int>(f->plans_.size())) continue;
    const auto j = nlohmann::json::parse(e.data_json, nullptr, false);
    if (j.is_discarded() || !j.contains("goal") || !j["goal"].is_array() || j["goal"].size() < 2) continue;
    Plan p;
    p.step = e.step;
    p.goal = {j["goal"][0].get<double>(), j["goal"][1].get<double>()};
    if (j.contains("path") && j["path"].is_array())
      for (const auto& q : j["path"])
        if (q.is_array() && q.size() >= 2) p.path.emplace_back(q[0].get<double>(), q[1].get<double>());
    f->plans_[e.robot].push_back(std::move(p));
  }
  for (auto& plans : f->plans_)
    std::stable_sort(plans.begin(), plans.end(), [](const Plan& a, const Plan& b) { return a.step < b.step; });

  f->grids_ = store.grids(trial_id);
  std::stable_sort(f->grids_.begin(), f->grids_.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
  for (const StoredGrid& g : f->grids_) f->frontiers_.push_back(find_frontier_cells(g.geometry, g.states));
  f->landmarks_ = store.landmarks(trial_id);

  f->map_error_rms_ = f->trial_.result().metrics.map_error_rms_m;  // NaN when not recorded
  return f;
}

namespace {

// index of the last element whose step is <= step, or -1
template <class T, class StepOf>
int last_at_or_before(const std::vector<T>& v, int step, StepOf step_of) {
  auto it = std::upper_bound(v.begin(), v.end(), step, [&](int s, const T& x) { return s < step_of(x); });
  return static_cast<int>(it - v.begin()) - 1;
}

}  // namespace

Frame TrialFrames::frame(int step) const {
  Frame f;
  step = std::max(step, first_step());
  f.step = std::min(step, last_step());
  f.final = f.step == last_step();
  const int t = last_at_or_before(team_steps_, f.step, [](const StoredTeamStep& s) { return s.record.step; });
  if (t >= 0) {
    f.time = team_steps_[t].record.time;
    f.explored_fraction = team_steps_[t].record.explored_fraction;
  } else {
    f.time = f.step * config_.simulation.dt;
  }
  const int g = last_at_or_before(grids_, f.step, [](const StoredGrid& s) { return s.step; });
  if (g >= 0) {
    f.grid = &grids_[g];
    f.frontier_cells = &frontiers_[g];
  }
  for (int r = 0; r < robot_count(); ++r) {
    const auto& rows = robot_steps_[r];
    int i = last_at_or_before(rows, f.step, [](const StoredRobotStep& s) { return s.step; });
    if (rows.empty()) continue;
    if (i < 0) i = 0;
    RobotFrame rf;
    rf.robot = r;
    rf.record = rows[i].record;
    rf.trajectory_length = i + 1;
    const int p = last_at_or_before(plans_[r], f.step, [](const Plan& x) { return x.step; });
    if (p >= 0) rf.plan = &plans_[r][p];
    f.robots.push_back(std::move(rf));
  }
  return f;
}

}  // namespace explora::render
