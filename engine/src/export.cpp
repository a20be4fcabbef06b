// Trial exports (export.h). Everything is read back from the store; the truth map is recompiled
// from the stored scenario text and configuration, which is what the trial ran on.
#include "explora/export.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <Eigen/Geometry>

#include "explora/error.h"
#include "explora/geometry.h"
#include "explora/ros_map.h"
#include "explora/world.h"

namespace explora {
namespace {

namespace fs = std::filesystem;

// per-step odometry edge information (x, y in 1/m^2, theta in 1/rad^2): the graph carries the
// estimated poses, not the raw odometry, so a fixed, documented weight is used
constexpr double kEdgeInfoXY = 100.0;
constexpr double kEdgeInfoTheta = 400.0;

void write_text(const fs::path& path, const std::string& text, std::vector<std::string>& written) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError({path.string(), 0, 0}, "cannot write file");
  written.push_back(path.string());
}

StoredTrial find_trial(const Store& store, const std::string& trial_id) {
  const std::optional<StoredTrial> t = store.trial(trial_id);
  if (!t) throw InputError({store.path(), 0, 0}, "trial", trial_id, "no such trial in this store");
  return *t;
}

std::map<int, double> step_times(const Store& store, const std::string& trial_id) {
  std::map<int, double> times;
  for (const StoredTeamStep& s : store.team_steps(trial_id)) times[s.record.step] = s.record.time;
  return times;
}

std::string tum_line(double time, const Pose2& p) {
  // 2-D pose: z = 0 and a yaw-only quaternion, scalar last as TUM wants
  return fmt::format("{:.6f} {:.9g} {:.9g} 0 0 0 {:.9g} {:.9g}\n", time, p.x, p.y, std::sin(p.theta / 2.0),
                     std::cos(p.theta / 2.0));
}

void export_ros_map(const Store& store, const StoredTrial& t, const fs::path& dir, std::vector<std::string>& written) {
  const std::optional<std::string> content = store.scenario_content(t.trial_id);
  const Scenario scenario = parse_scenario(content.value_or(""), store.path() + ": trial " + t.trial_id + " scenario");
  const TrialConfig config = t.config();
  const double resolution = config.grid.resolution;
  const double margin = config.grid.margin;
  const World world(scenario, resolution, margin);
  const GridGeometry& g = world.geometry();
  std::vector<std::int8_t> truth(g.size(), kMapUnknown);
  for (int i = 0; i < g.size(); ++i) {
    const Eigen::Vector2d c = g.cell_center(i);
    if (world.occupied()[i]) {
      truth[i] = kMapOccupied;
    } else if (scenario.bounds.contains(c.x(), c.y())) {
      truth[i] = kMapFree;
    }
  }
  save_ros_map((dir / "true_map.yaml").string(), g, truth);
  written.push_back((dir / "true_map.yaml").string());
  written.push_back((dir / "true_map.pgm").string());
  const std::vector<StoredGrid> grids = store.grids(t.trial_id);
  if (grids.empty()) return;
  const StoredGrid& last = grids.back();
  std::vector<std::int8_t> estimated(last.states.size(), kMapUnknown);
  for (std::size_t i = 0; i < estimated.size(); ++i) {
    const auto s = static_cast<CellState>(last.states[i]);
    estimated[i] = s == CellState::kFree ? kMapFree : s == CellState::kOccupied ? kMapOccupied : kMapUnknown;
  }
  save_ros_map((dir / "estimated_map.yaml").string(), last.geometry, estimated);
  written.push_back((dir / "estimated_map.yaml").string());
  written.push_back((dir / "estimated_map.pgm").string());
}

void export_tum(const Store& store, const StoredTrial& t, const fs::path& dir, std::vector<std::string>& written) {
  const std::map<int, double> times = step_times(store, t.trial_id);
  std::vector<std::string> truth(t.robots), estimate(t.robots);
  const std::string header = fmt::format("# explora trial {} robot {{}} ({{}}): timestamp tx ty tz qx qy qz qw\n", t.trial_id);
  for (int r = 0; r < t.robots; ++r) {
    truth[r] = fmt::format(fmt::runtime(header), r, "true");
    estimate[r] = fmt::format(fmt::runtime(header), r, "estimated");
  }
  for (const StoredRobotStep& s : store.robot_steps(t.trial_id)) {
    if (s.robot < 0 || s.robot >= t.robots) continue;
    const auto it = times.find(s.step);
    const double time = it != times.end() ? it->second : static_cast<double>(s.step);
    truth[s.robot] += tum_line(time, s.record.true_pose);
    estimate[s.robot] += tum_line(time, s.record.estimated_pose);
  }
  for (int r = 0; r < t.robots; ++r) {
    write_text(dir / fmt::format("robot{}_true.tum", r), truth[r], written);
    write_text(dir / fmt::format("robot{}_estimated.tum", r), estimate[r], written);
  }
}

void export_csv(const Store& store, const StoredTrial& t, const fs::path& dir, std::vector<std::string>& written) {
  std::string text = "id,true_id,x,y,z,var_x,var_y,var_z\n";
  for (const LandmarkEstimate& l : store.landmarks(t.trial_id)) {
    text += fmt::format("{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", l.id, l.true_id, l.position.x(),
                        l.position.y(), l.position.z(), l.covariance(0, 0), l.covariance(1, 1), l.covariance(2, 2));
  }
  write_text(dir / "landmarks.csv", text, written);
}

void export_g2o(const Store& store, const StoredTrial& t, const fs::path& dir, std::vector<std::string>& written) {
  std::string text = fmt::format("# explora trial {}: estimated poses and landmarks\n", t.trial_id);
  std::vector<int> last_vertex(t.robots, -1);
  std::vector<Pose2> last_pose(t.robots);
  std::string edges;
  int next_id = 0;
  for (const StoredRobotStep& s : store.robot_steps(t.trial_id)) {
    if (s.robot < 0 || s.robot >= t.robots) continue;
    const Pose2& p = s.record.estimated_pose;
    const int id = next_id++;
    text += fmt::format("VERTEX_SE2 {} {:.9g} {:.9g} {:.9g}\n", id, p.x, p.y, p.theta);
    if (last_vertex[s.robot] < 0) {
      // the start poses are known: they fix the gauge, as in the trial
      edges += fmt::format("FIX {}\n", id);
    } else {
      // the motion in the previous pose's frame: translation then rotation, as g2o reads it
      const Eigen::Vector2d dt = last_pose[s.robot].inverse_transform(p.position());
      const Pose2 d{dt.x(), dt.y(), wrap_angle(p.theta - last_pose[s.robot].theta)};
      edges += fmt::format("EDGE_SE2 {} {} {:.9g} {:.9g} {:.9g} {} 0 0 {} 0 {}\n", last_vertex[s.robot], id, d.x, d.y,
                           d.theta, kEdgeInfoXY, kEdgeInfoXY, kEdgeInfoTheta);
    }
    last_vertex[s.robot] = id;
    last_pose[s.robot] = p;
  }
  for (const LandmarkEstimate& l : store.landmarks(t.trial_id)) {
    const int id = next_id++;
    text += fmt::format("VERTEX_XY {} {:.9g} {:.9g}\n", id, l.position.x(), l.position.y());
    int nearest = -1;
    double best = 0.0;
    for (int r = 0; r < t.robots; ++r) {
      if (last_vertex[r] < 0) continue;
      const double d = (last_pose[r].position() - l.position.head<2>()).norm();
      if (nearest < 0 || d < best) {
        nearest = r;
        best = d;
      }
    }
    if (nearest < 0) continue;
    const Eigen::Vector2d m = last_pose[nearest].inverse_transform(l.position.head<2>());
    // information of the landmark's own xy estimate, rotated into the pose frame
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(last_pose[nearest].theta).toRotationMatrix();
    Eigen::Matrix2d cov = R.transpose() * l.covariance.topLeftCorner<2, 2>() * R;
    Eigen::Matrix2d info = Eigen::Matrix2d::Identity();
    if (cov.determinant() > 1e-18) info = cov.inverse();
    edges += fmt::format("EDGE_SE2_XY {} {} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g}\n", last_vertex[nearest], id, m.x(), m.y(),
                         info(0, 0), info(0, 1), info(1, 1));
  }
  write_text(dir / "graph.g2o", text + edges, written);
}

}  // namespace

std::vector<std::string> export_trial(const Store& store, const std::string& trial_id, const std::string& format,
                                      const std::string& dir) {
  if (std::find(kExportFormats.begin(), kExportFormats.end(), format) == kExportFormats.end()) {
    throw InputError({"--format", 0, 0}, "format", format, "must be one of ros-map, tum, csv, g2o");
  }
  const StoredTrial t = find_trial(store, trial_id);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw InputError({dir, 0, 0}, "cannot create the output directory");
  std::vector<std::string> written;
  if (format == "ros-map") export_ros_map(store, t, dir, written);
  if (format == "tum") export_tum(store, t, dir, written);
  if (format == "csv") export_csv(store, t, dir, written);
  if (format == "g2o") export_g2o(store, t, dir, written);
  return written;
}

}  // namespace explora
