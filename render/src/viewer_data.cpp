#include "explora/render/viewer_data.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>

#include "explora/error.h"

namespace explora::render {

namespace {

using nlohmann::json;

// lengths and angles to 1e-4 (0.1 mm, 0.1 mrad): the JSON writer prints the shortest text that
// reads back as the same double, so a rounded value costs at most its digits
double q(double v) { return std::isfinite(v) ? std::round(v * 1e4) / 1e4 : v; }
// covariances span many decades: four significant digits, through text, so that the double is
// the one nearest the 4-digit decimal and prints as such
double sig4(double v) {
  if (!std::isfinite(v) || v == 0.0) return v;
  return std::strtod(fmt::format("{:.4g}", v).c_str(), nullptr);
}

std::string css(const Rgb& c) {
  auto byte = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  return fmt::format("#{:02x}{:02x}{:02x}", byte(c.r), byte(c.g), byte(c.b));
}

json style_json(const Style& s) {
  json robots = json::array();
  for (const Rgb& c : s.robots) robots.push_back(css(c));
  return {{"name", s.name},         {"background", css(s.background)}, {"free", css(s.free)},
          {"occupied", css(s.occupied)}, {"unknown", css(s.unknown)},   {"frontier", css(s.frontier)},
          {"wall", css(s.wall)},     {"true_landmark", css(s.true_landmark)},
          {"estimated_landmark", css(s.estimated_landmark)}, {"text", css(s.text)},
          {"robots", robots},        {"fov_alpha", s.fov_alpha},         {"line_width", s.line_width},
          {"wall_width", s.wall_width}, {"marker_size", s.marker_size}};
}

json world_json(const TrialFrames& t) {
  const Scenario& sc = t.scenario();
  const Bounds& b = sc.bounds;
  // the renderer's view: the bounds and 3 % around them (MapView)
  const double margin = 0.03 * std::max(b.width(), b.height());
  json walls = json::array();
  for (const Segment& s : sc.all_segments())
    for (double v : {s.a.x(), s.a.y(), s.b.x(), s.b.y()}) walls.push_back(q(v));
  json polygons = json::array();
  for (const auto& poly : sc.polygons) {
    json p = json::array();
    for (const auto& v : poly) p.insert(p.end(), {q(v.x()), q(v.y())});
    polygons.push_back(std::move(p));
  }
  json landmarks = json::array();
  for (const Landmark& m : sc.landmarks) landmarks.push_back({m.id, q(m.position.x()), q(m.position.y())});
  return {{"bounds", {q(b.xmin), q(b.ymin), q(b.xmax), q(b.ymax)}},
          {"view", {q(b.xmin - margin), q(b.ymin - margin), q(b.xmax + margin), q(b.ymax + margin)}},
          {"walls", walls},
          {"polygons", polygons},
          {"landmarks", landmarks},
          // the cone is cut by the wall segments; a ROS map's occupied cells are not segments
          {"map_cells_not_drawn", sc.map != nullptr}};
}

// one run per entry: length * 3 + state (CellState 0 unknown, 1 free, 2 occupied)
json run_lengths(const std::vector<std::uint8_t>& states) {
  json runs = json::array();
  std::size_t i = 0;
  while (i < states.size()) {
    std::size_t j = i;
    while (j < states.size() && states[j] == states[i]) ++j;
    runs.push_back(static_cast<std::int64_t>(j - i) * 3 + std::min<int>(states[i], 2));
    i = j;
  }
  return runs;
}

// increasing cell indices as their first value, then the differences
json deltas(const std::vector<int>& cells) {
  json out = json::array();
  int last = 0;
  for (int c : cells) {
    out.push_back(c - last);
    last = c;
  }
  return out;
}

// estimated landmarks with what their association got wrong: one created from an unknown
// landmark, or a second (third, ...) estimate of a landmark already mapped (the back end failed
// to associate a re-observation). The first one created (smallest back-end id) counts as right.
json landmark_estimates_json(const TrialFrames& t) {
  std::map<int, const Landmark*> truth;
  for (const Landmark& l : t.scenario().landmarks) truth[l.id] = &l;
  std::vector<const LandmarkEstimate*> order;
  for (const LandmarkEstimate& e : t.landmark_estimates()) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(), [](const auto* a, const auto* b) { return a->id < b->id; });
  std::map<int, int> seen;
  json out = json::array();
  for (const LandmarkEstimate* e : order) {
    const auto it = truth.find(e->true_id);
    std::string error;
    double distance = kNoValue;
    if (it == truth.end()) {
      error = "unknown";
    } else {
      distance = (e->position - it->second->position).norm();
      if (seen[e->true_id]++ > 0) error = "duplicate";
    }
    const Eigen::Matrix3d& c = e->covariance;
    out.push_back({{"id", e->id},
                   {"true_id", e->true_id},
                   {"x", q(e->position.x())},
                   {"y", q(e->position.y())},
                   {"cov", {sig4(c(0, 0)), sig4(c(0, 1)), sig4(c(1, 1))}},
                   {"error_m", q(distance)},
                   {"association", error.empty() ? json(nullptr) : json(error)}});
  }
  return out;
}

}  // namespace

json viewer_data(const TrialFrames& t, const Style& style, const std::vector<StoredTeamStep>& team_steps,
                 const std::vector<StoredEvent>& events, const ViewerDataOptions& options) {
  if (options.every < 1)
    throw InputError({"--every", 0, 0}, "every", std::to_string(options.every), "must be 1 or more");
  const StoredTrial& st = t.trial();
  const TrialConfig& cfg = t.config();

  // the kept steps: every K-th recorded one and the last
  const std::vector<int>& all = t.steps();
  std::vector<int> kept;
  for (std::size_t i = 0; i < all.size(); i += static_cast<std::size_t>(options.every)) kept.push_back(all[i]);
  if (kept.back() != all.back()) kept.push_back(all.back());

  std::map<int, const StoredTeamStep*> team_by_step;
  for (const StoredTeamStep& s : team_steps) team_by_step[s.record.step] = &s;

  json steps = {{"recorded", all.size()}, {"kept", kept.size()}, {"every", options.every},
                {"step", json::array()}, {"time", json::array()}, {"explored", json::array()},
                {"nees", json::array()}, {"nees_dof", json::array()}, {"landmarks_mapped", json::array()}};
  const int robots = t.robot_count();
  json robot_rows = json::array();
  for (int r = 0; r < robots; ++r)
    robot_rows.push_back({{"tx", json::array()}, {"ty", json::array()}, {"tt", json::array()},
                          {"ex", json::array()}, {"ey", json::array()}, {"et", json::array()},
                          {"cxx", json::array()}, {"cxy", json::array()}, {"cyy", json::array()},
                          {"gx", json::array()}, {"gy", json::array()}, {"behaviour", json::array()},
                          {"collided", json::array()}, {"plan", json::array()}});
  std::vector<std::string> behaviours;
  auto behaviour_index = [&](const std::string& b) {
    const auto it = std::find(behaviours.begin(), behaviours.end(), b);
    if (it != behaviours.end()) return static_cast<int>(it - behaviours.begin());
    behaviours.push_back(b);
    return static_cast<int>(behaviours.size()) - 1;
  };
  // each distinct plan and grid snapshot once, referred to by index from the steps
  std::vector<std::map<const Plan*, int>> plan_index(robots);
  json plans = json::array();
  for (int r = 0; r < robots; ++r) plans.push_back(json::array());
  std::map<const StoredGrid*, int> grid_index;
  json grids = json::array();
  json grid_of_step = json::array();

  for (const int step : kept) {
    const Frame f = t.frame(step);
    steps["step"].push_back(f.step);
    steps["time"].push_back(q(f.time));
    steps["explored"].push_back(q(f.explored_fraction));
    const auto ts = team_by_step.find(f.step);
    const bool has_team = ts != team_by_step.end();
    steps["nees"].push_back(has_team ? sig4(ts->second->record.nees) : 0.0);
    steps["nees_dof"].push_back(has_team ? ts->second->record.nees_dof : 0);
    steps["landmarks_mapped"].push_back(has_team ? ts->second->record.landmarks_mapped : 0);
    int g = -1;
    if (f.grid) {
      auto [it, fresh] = grid_index.emplace(f.grid, static_cast<int>(grids.size()));
      if (fresh) {
        const GridGeometry& geo = f.grid->geometry;
        grids.push_back({{"step", f.grid->step}, {"origin", {q(geo.origin_x), q(geo.origin_y)}},
                         {"resolution", geo.resolution}, {"width", geo.width}, {"height", geo.height},
                         {"runs", run_lengths(f.grid->states)},
                         {"frontier", f.frontier_cells ? deltas(*f.frontier_cells) : json::array()}});
      }
      g = it->second;
    }
    grid_of_step.push_back(g);
    for (const RobotFrame& rf : f.robots) {
      json& row = robot_rows[rf.robot];
      const RobotStepRecord& rec = rf.record;
      row["tx"].push_back(q(rec.true_pose.x));
      row["ty"].push_back(q(rec.true_pose.y));
      row["tt"].push_back(q(rec.true_pose.theta));
      row["ex"].push_back(q(rec.estimated_pose.x));
      row["ey"].push_back(q(rec.estimated_pose.y));
      row["et"].push_back(q(rec.estimated_pose.theta));
      row["cxx"].push_back(sig4(rec.pose_covariance(0, 0)));
      row["cxy"].push_back(sig4(rec.pose_covariance(0, 1)));
      row["cyy"].push_back(sig4(rec.pose_covariance(1, 1)));
      // no target: null, so that a goal at the origin stays a goal
      row["gx"].push_back(rec.has_goal ? json(q(rec.goal.x())) : json(nullptr));
      row["gy"].push_back(rec.has_goal ? json(q(rec.goal.y())) : json(nullptr));
      row["behaviour"].push_back(behaviour_index(rec.behaviour));
      row["collided"].push_back(rec.collided ? 1 : 0);
      int p = -1;
      if (rf.plan) {
        auto [it, fresh] = plan_index[rf.robot].emplace(rf.plan, static_cast<int>(plans[rf.robot].size()));
        if (fresh) {
          json path = json::array();
          for (const auto& v : rf.plan->path) path.insert(path.end(), {q(v.x()), q(v.y())});
          plans[rf.robot].push_back({{"step", rf.plan->step}, {"goal", {q(rf.plan->goal.x()), q(rf.plan->goal.y())}},
                                     {"path", path}});
        }
        p = it->second;
      }
      row["plan"].push_back(p);
    }
  }
  steps["grid"] = std::move(grid_of_step);

  json event_rows = json::array();
  for (const StoredEvent& e : events) {
    json data = json::parse(e.data_json, nullptr, false);
    if (data.is_discarded()) data = e.data_json;  // keep what is there, as text
    event_rows.push_back({e.step, e.robot, e.type, std::move(data)});
  }

  const json metrics = st.result().to_json();  // the typed read-back, in the stored names
  const std::vector<Eigen::Vector2d> footprint = cfg.robot.footprint_points();
  json fp = json::array();
  for (const auto& v : footprint) fp.insert(fp.end(), {q(v.x()), q(v.y())});
  const CameraConfig& cam = cfg.camera;

  return {
      {"format", "explora-viewer"},
      {"version", kViewerFormatVersion},
      {"quantum", {{"length_m", 1e-4}, {"angle_rad", 1e-4}, {"covariance_digits", 4}}},
      {"trial",
       {{"id", st.trial_id}, {"scenario", st.scenario_name}, {"planner", st.planner}, {"slam", st.slam},
        {"robots", st.robots}, {"seed", std::to_string(st.seed)}, {"code_version", st.code_version},
        {"status", st.status}, {"termination", st.termination}, {"reason", st.reason},
        {"started_at", st.started_at}, {"finished_at", st.finished_at}, {"steps", st.steps},
        {"dt", cfg.simulation.dt}}},
      {"metrics", metrics},
      {"style", style_json(style)},
      {"world", world_json(t)},
      {"robot", {{"footprint", fp}, {"radius", q(cfg.robot.footprint_radius())}}},
      {"camera", {{"offset", {q(cam.offset_x), q(cam.offset_y)}}, {"half_fov", q(std::atan2(0.5 * cam.width_px, cam.focal_px))},
                  {"range", q(cam.range_max)}}},
      {"comms", {{"range", cfg.comms.range}, {"loss_probability", cfg.comms.loss_probability}}},
      {"steps", std::move(steps)},
      {"robots", std::move(robot_rows)},
      {"behaviours", behaviours},
      {"plans", std::move(plans)},
      {"grids", std::move(grids)},
      {"landmark_estimates", landmark_estimates_json(t)},
      {"events", std::move(event_rows)},
  };
}

}  // namespace explora::render
