// The store's private parts, shared by its files (one concept each): the schema (schema.cpp),
// the column codecs (codec.cpp), the recorder (recorder.cpp), opening a store (store.cpp), the
// readers (readers.cpp), the content digest (digest.cpp) and merging shards (merge.cpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "explora/error.h"
#include "explora/store.h"
#include "sqlite.h"

namespace explora {
namespace store_internal {

// rows are buffered and written in one short transaction every this many steps, so the write
// lock is held for milliseconds, not for the whole trial (other workers share the file)
inline constexpr std::size_t kFlushSteps = 256;
// compressed grid bytes buffered before a flush, whatever the step count
inline constexpr std::size_t kFlushGridBytes = 16u << 20;
// a busy file (another worker committing) is retried this long before failing
inline constexpr int kBusyTimeoutMs = 60000;
inline constexpr const char* kGridEncoding = "zlib-u8";

// schema {kStoreSchemaVersion}; docs/schema.md describes every column
extern const char* const kSchemaSql;

// child tables first: a trial is deleted bottom-up (the cascade would do it too, but only with
// foreign_keys on, which a user's own connection may not have)
inline constexpr const char* kTrialTables[] = {"trial_starts", "robot_steps", "team_steps", "events",
                                        "grids",        "landmarks",   "trials"};

inline constexpr const char* kInsertTrial =
    "INSERT INTO trials (trial_id, scenario_name, scenario_hash, scenario_content, planner, slam, robots, seed, "
    "config_json, code_version, status, started_at, reason) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, 'running', ?11, "
    "?12)";
inline constexpr const char* kInsertStart = "INSERT INTO trial_starts (trial_id, robot, x, y, theta) VALUES (?1, ?2, ?3, ?4, ?5)";
inline constexpr const char* kInsertRobotStep =
    "INSERT INTO robot_steps (trial_id, step, robot, true_x, true_y, true_theta, est_x, est_y, est_theta, "
    "cov_xx, cov_xy, cov_xt, cov_yy, cov_yt, cov_tt, v, w, has_goal, goal_x, goal_y, laser_hits, observations, "
    "collided, behaviour) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, "
    "?19, ?20, ?21, ?22, ?23, ?24)";
inline constexpr const char* kInsertTeamStep =
    "INSERT INTO team_steps (trial_id, step, time, explored_fraction, frontier_cells, known_cells, landmarks_mapped, "
    "slam_matched, slam_new, slam_rejected, nis, nis_dof, nees, nees_dof, assoc_true, assoc_false, assoc_missed, "
    "assoc_duplicates, landmarks_rejected_full) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19)";
inline constexpr const char* kInsertEvent =
    "INSERT INTO events (trial_id, seq, step, robot, type, data_json) VALUES (?1, ?2, ?3, ?4, ?5, ?6)";
inline constexpr const char* kInsertGrid =
    "INSERT OR REPLACE INTO grids (trial_id, step, origin_x, origin_y, resolution, width, height, encoding, data) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)";
inline constexpr const char* kInsertLandmark =
    "INSERT INTO landmarks (trial_id, landmark_id, true_id, x, y, z, cov_xx, cov_xy, cov_xz, cov_yy, cov_yz, cov_zz) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)";

inline constexpr const char* kTrialColumns =
    "trial_id, scenario_name, scenario_hash, planner, slam, robots, seed, config_json, code_version, status, "
    "termination, reason, metrics_json, started_at, finished_at, steps";

std::string utc_now();
// the seed is a uint64; SQLite integers are int64, so it is stored bit-cast (two's complement)
inline std::int64_t seed_to_sql(std::uint64_t seed) { return static_cast<std::int64_t>(seed); }
inline std::uint64_t seed_from_sql(std::int64_t value) { return static_cast<std::uint64_t>(value); }
std::string compress_states(const std::vector<std::uint8_t>& states);
std::vector<std::uint8_t> decompress_states(std::string_view data, std::size_t cells);
// percent-encodes a path for a "file:" URI
std::string file_uri(const std::string& path, const char* query);
void put_pose(sqlite::Statement& s, int first, const Pose2& p);
Pose2 get_pose(const sqlite::Statement& s, int first);
// the upper triangle (00 01 02 11 12 22) of a symmetric 3x3 matrix
void put_upper(sqlite::Statement& s, int first, const Eigen::Matrix3d& m);
Eigen::Matrix3d get_upper(const sqlite::Statement& s, int first);

/// The recorder of Store::make_recorder (recorder.cpp).
std::unique_ptr<TrialRecorder> make_store_recorder(sqlite::Database& db, std::string path, bool& active);

}  // namespace store_internal

struct Store::Impl {
  std::string path;
  OpenMode mode = OpenMode::kReadOnly;
  std::unique_ptr<sqlite::Database> db;
  bool recorder_active = false;
};

}  // namespace explora
