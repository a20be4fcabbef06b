// The store's tables (docs/schema.md). REAL columns are nullable because SQLite stores NaN as NULL
// (read back as NaN).
#include "store_internal.h"

namespace explora::store_internal {

const char* const kSchemaSql = R"sql(
CREATE TABLE trials (
  trial_id TEXT NOT NULL PRIMARY KEY,
  scenario_name TEXT NOT NULL,
  scenario_hash TEXT NOT NULL,
  scenario_content TEXT NOT NULL,
  planner TEXT NOT NULL,
  slam TEXT NOT NULL,
  robots INTEGER NOT NULL,
  seed INTEGER NOT NULL,
  config_json TEXT NOT NULL,
  code_version TEXT NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('running', 'finished', 'failed')),
  termination TEXT NOT NULL DEFAULT '',
  reason TEXT NOT NULL DEFAULT '',
  metrics_json TEXT,
  steps INTEGER NOT NULL DEFAULT 0,
  started_at TEXT NOT NULL,
  finished_at TEXT
) STRICT;
CREATE TABLE trial_starts (
  trial_id TEXT NOT NULL REFERENCES trials (trial_id) ON DELETE CASCADE,
  robot INTEGER NOT NULL,
  x REAL, y REAL, theta REAL,
  PRIMARY KEY (trial_id, robot)
) STRICT, WITHOUT ROWID;
CREATE TABLE robot_steps (
  trial_id TEXT NOT NULL REFERENCES trials (trial_id) ON DELETE CASCADE,
  step INTEGER NOT NULL,
  robot INTEGER NOT NULL,
  true_x REAL, true_y REAL, true_theta REAL,
  est_x REAL, est_y REAL, est_theta REAL,
  cov_xx REAL, cov_xy REAL, cov_xt REAL, cov_yy REAL, cov_yt REAL, cov_tt REAL,
  v REAL, w REAL,
  has_goal INTEGER NOT NULL,
  goal_x REAL, goal_y REAL,
  laser_hits INTEGER NOT NULL,
  observations INTEGER NOT NULL,
  collided INTEGER NOT NULL,
  behaviour TEXT NOT NULL,
  PRIMARY KEY (trial_id, step, robot)
) STRICT, WITHOUT ROWID;
CREATE TABLE team_steps (
  trial_id TEXT NOT NULL REFERENCES trials (trial_id) ON DELETE CASCADE,
  step INTEGER NOT NULL,
  time REAL,
  explored_fraction REAL,
  frontier_cells INTEGER NOT NULL,
  known_cells INTEGER NOT NULL,
  landmarks_mapped INTEGER NOT NULL,
  slam_matched INTEGER NOT NULL,
  slam_new INTEGER NOT NULL,
  slam_rejected INTEGER NOT NULL,
  nis REAL,
  nis_dof INTEGER NOT NULL,
  nees REAL,
  nees_dof INTEGER NOT NULL,
  assoc_true INTEGER NOT NULL,
  assoc_false INTEGER NOT NULL,
  assoc_missed INTEGER NOT NULL,
  assoc_duplicates INTEGER NOT NULL,
  landmarks_rejected_full INTEGER NOT NULL,
  PRIMARY KEY (trial_id, step)
) STRICT, WITHOUT ROWID;
CREATE TABLE events (
  trial_id TEXT NOT NULL REFERENCES trials (trial_id) ON DELETE CASCADE,
  seq INTEGER NOT NULL,
  step INTEGER NOT NULL,
  robot INTEGER NOT NULL,
  type TEXT NOT NULL,
  data_json TEXT NOT NULL,
  PRIMARY KEY (trial_id, seq)
) STRICT, WITHOUT ROWID;
CREATE TABLE grids (
  trial_id TEXT NOT NULL REFERENCES trials (trial_id) ON DELETE CASCADE,
  step INTEGER NOT NULL,
  origin_x REAL NOT NULL,
  origin_y REAL NOT NULL,
  resolution REAL NOT NULL,
  width INTEGER NOT NULL,
  height INTEGER NOT NULL,
  encoding TEXT NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY (trial_id, step)
) STRICT;
CREATE TABLE landmarks (
  trial_id TEXT NOT NULL REFERENCES trials (trial_id) ON DELETE CASCADE,
  landmark_id INTEGER NOT NULL,
  true_id INTEGER NOT NULL,
  x REAL, y REAL, z REAL,
  cov_xx REAL, cov_xy REAL, cov_xz REAL, cov_yy REAL, cov_yz REAL, cov_zz REAL,
  PRIMARY KEY (trial_id, landmark_id)
) STRICT, WITHOUT ROWID;
)sql";

}  // namespace explora::store_internal
