// The store's readers: the row mapping of each table, from its columns to the typed records.
#include <fmt/format.h>

#include "store_internal.h"

namespace explora {

using namespace store_internal;

namespace {

StoredTrial read_trial(const sqlite::Statement& s) {
  StoredTrial t;
  t.trial_id = s.column_text(0);
  t.scenario_name = s.column_text(1);
  t.scenario_hash = s.column_text(2);
  t.planner = s.column_text(3);
  t.slam = s.column_text(4);
  t.robots = s.column_int(5);
  t.seed = seed_from_sql(s.column_int64(6));
  t.config_json = s.column_text(7);
  t.code_version = s.column_text(8);
  t.status = s.column_text(9);
  t.termination = s.column_text(10);
  t.reason = s.column_text(11);
  t.metrics_json = s.column_text(12);
  t.started_at = s.column_text(13);
  t.finished_at = s.column_text(14);
  t.steps = s.column_int(15);
  return t;
}

}  // namespace

std::vector<StoredTrial> Store::trials() const {
  sqlite::Statement& s = impl_->db->cached(fmt::format("SELECT {} FROM trials ORDER BY trial_id", kTrialColumns));
  std::vector<StoredTrial> out;
  while (s.step()) {
    out.push_back(read_trial(s));
    out.back().store_path = impl_->path;
  }
  return out;
}

std::optional<StoredTrial> Store::trial(const std::string& trial_id) const {
  sqlite::Statement& s = impl_->db->cached(fmt::format("SELECT {} FROM trials WHERE trial_id = ?1", kTrialColumns));
  s.bind(1, trial_id);
  std::optional<StoredTrial> out;
  if (s.step()) {
    out = read_trial(s);
    out->store_path = impl_->path;
  }
  s.reset();
  return out;
}

std::optional<std::string> Store::scenario_content(const std::string& trial_id) const {
  sqlite::Statement& s = impl_->db->cached("SELECT scenario_content FROM trials WHERE trial_id = ?1");
  s.bind(1, trial_id);
  std::optional<std::string> out;
  if (s.step()) out = s.column_text(0);
  s.reset();
  return out;
}

std::vector<Pose2> Store::start_poses(const std::string& trial_id) const {
  sqlite::Statement& s = impl_->db->cached("SELECT x, y, theta FROM trial_starts WHERE trial_id = ?1 ORDER BY robot");
  s.bind(1, trial_id);
  std::vector<Pose2> out;
  while (s.step()) out.push_back(get_pose(s, 0));
  return out;
}

std::vector<StoredRobotStep> Store::robot_steps(const std::string& trial_id) const {
  sqlite::Statement& s = impl_->db->cached(
      "SELECT step, robot, true_x, true_y, true_theta, est_x, est_y, est_theta, cov_xx, cov_xy, cov_xt, cov_yy, "
      "cov_yt, cov_tt, v, w, has_goal, goal_x, goal_y, laser_hits, observations, collided, behaviour "
      "FROM robot_steps WHERE trial_id = ?1 ORDER BY step, robot");
  s.bind(1, trial_id);
  std::vector<StoredRobotStep> out;
  while (s.step()) {
    StoredRobotStep row;
    row.step = s.column_int(0);
    row.robot = s.column_int(1);
    RobotStepRecord& r = row.record;
    r.true_pose = get_pose(s, 2);
    r.estimated_pose = get_pose(s, 5);
    r.pose_covariance = get_upper(s, 8);
    r.command.v = s.column_double(14);
    r.command.w = s.column_double(15);
    r.has_goal = s.column_int64(16) != 0;
    r.goal = {s.column_double(17), s.column_double(18)};
    r.laser_hits = s.column_int(19);
    r.observations = s.column_int(20);
    r.collided = s.column_int64(21) != 0;
    r.behaviour = s.column_text(22);
    out.push_back(std::move(row));
  }
  return out;
}

std::vector<StoredTeamStep> Store::team_steps(const std::string& trial_id) const {
  sqlite::Statement& s = impl_->db->cached(
      "SELECT step, time, explored_fraction, frontier_cells, known_cells, landmarks_mapped, slam_matched, slam_new, "
      "slam_rejected, nis, nis_dof, nees, nees_dof, assoc_true, assoc_false, assoc_missed, assoc_duplicates, "
      "landmarks_rejected_full FROM team_steps WHERE trial_id = ?1 ORDER BY step");
  s.bind(1, trial_id);
  std::vector<StoredTeamStep> out;
  while (s.step()) {
    StoredTeamStep row;
    TeamStepRecord& t = row.record;
    t.step = s.column_int(0);
    t.time = s.column_double(1);
    t.explored_fraction = s.column_double(2);
    t.frontier_cells = s.column_int(3);
    t.known_cells = s.column_int(4);
    t.landmarks_mapped = s.column_int(5);
    t.slam.matched = s.column_int(6);
    t.slam.new_landmarks = s.column_int(7);
    t.slam.rejected = s.column_int(8);
    t.slam.nis = s.column_double(9);
    t.slam.nis_dof = s.column_int(10);
    t.nees = s.column_double(11);
    t.nees_dof = s.column_int(12);
    t.slam.true_matches = s.column_int(13);
    t.slam.false_matches = s.column_int(14);
    t.slam.missed_matches = s.column_int(15);
    t.slam.duplicates = s.column_int(16);
    t.slam.capacity_rejected = s.column_int(17);
    out.push_back(row);
  }
  return out;
}

std::vector<StoredEvent> Store::events(const std::string& trial_id) const {
  sqlite::Statement& s = impl_->db->cached(
      "SELECT step, robot, type, data_json FROM events WHERE trial_id = ?1 ORDER BY step, seq");
  s.bind(1, trial_id);
  std::vector<StoredEvent> out;
  while (s.step()) out.push_back({s.column_int(0), s.column_int(1), s.column_text(2), s.column_text(3)});
  return out;
}

std::vector<StoredGrid> Store::grids(const std::string& trial_id) const {
  sqlite::Statement& s = impl_->db->cached(
      "SELECT step, origin_x, origin_y, resolution, width, height, encoding, data FROM grids WHERE trial_id = ?1 "
      "ORDER BY step");
  s.bind(1, trial_id);
  std::vector<StoredGrid> out;
  while (s.step()) {
    StoredGrid g;
    g.step = s.column_int(0);
    g.geometry.origin_x = s.column_double(1);
    g.geometry.origin_y = s.column_double(2);
    g.geometry.resolution = s.column_double(3);
    g.geometry.width = s.column_int(4);
    g.geometry.height = s.column_int(5);
    const std::string encoding = s.column_text(6);
    if (encoding != kGridEncoding) {
      s.reset();
      throw std::runtime_error(fmt::format("store {}: grid of trial {} step {} has unknown encoding '{}'",
                                           impl_->path, trial_id, g.step, encoding));
    }
    try {
      g.states = decompress_states(s.column_bytes(7), static_cast<std::size_t>(g.geometry.size()));
    } catch (const std::runtime_error& e) {
      s.reset();
      throw std::runtime_error(fmt::format("store {}: trial {} step {}: {}", impl_->path, trial_id, g.step, e.what()));
    }
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<LandmarkEstimate> Store::landmarks(const std::string& trial_id) const {
  sqlite::Statement& s = impl_->db->cached(
      "SELECT landmark_id, true_id, x, y, z, cov_xx, cov_xy, cov_xz, cov_yy, cov_yz, cov_zz FROM landmarks "
      "WHERE trial_id = ?1 ORDER BY landmark_id");
  s.bind(1, trial_id);
  std::vector<LandmarkEstimate> out;
  while (s.step()) {
    LandmarkEstimate l;
    l.id = s.column_int(0);
    l.true_id = s.column_int(1);
    l.position = {s.column_double(2), s.column_double(3), s.column_double(4)};
    l.covariance = get_upper(s, 5);
    out.push_back(l);
  }
  return out;
}

}  // namespace explora
