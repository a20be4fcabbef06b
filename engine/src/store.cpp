#include "explora/store.h"

#include <sqlite3.h>
#include <zlib.h>

#include <cassert>
#include <cctype>
#include <chrono>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <ctime>
#include <fmt/format.h>
#include <unistd.h>

#include "explora/error.h"
#include "explora/rng.h"
#include "sqlite.h"

namespace explora {

namespace {

// rows are buffered and written in one short transaction every this many steps, so the write
// lock is held for milliseconds, not for the whole trial (other workers share the file)
constexpr std::size_t kFlushSteps = 256;
// compressed grid bytes buffered before a flush, whatever the step count
constexpr std::size_t kFlushGridBytes = 16u << 20;
// a busy file (another worker committing) is retried this long before failing
constexpr int kBusyTimeoutMs = 60000;
constexpr const char* kGridEncoding = "zlib-u8";

// schema 1; docs/schema.md describes every column. REAL columns are nullable because SQLite
// stores NaN as NULL (read back as NaN).
constexpr const char* kSchemaSql = R"sql(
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

// child tables first: a trial is deleted bottom-up (the cascade would do it too, but only with
// foreign_keys on, which a user's own connection may not have)
constexpr const char* kTrialTables[] = {"trial_starts", "robot_steps", "team_steps", "events",
                                        "grids",        "landmarks",   "trials"};

constexpr const char* kInsertTrial =
    "INSERT INTO trials (trial_id, scenario_name, scenario_hash, scenario_content, planner, slam, robots, seed, "
    "config_json, code_version, status, started_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, 'running', ?11)";
constexpr const char* kInsertStart = "INSERT INTO trial_starts (trial_id, robot, x, y, theta) VALUES (?1, ?2, ?3, ?4, ?5)";
constexpr const char* kInsertRobotStep =
    "INSERT INTO robot_steps (trial_id, step, robot, true_x, true_y, true_theta, est_x, est_y, est_theta, "
    "cov_xx, cov_xy, cov_xt, cov_yy, cov_yt, cov_tt, v, w, has_goal, goal_x, goal_y, laser_hits, observations, "
    "collided, behaviour) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, "
    "?19, ?20, ?21, ?22, ?23, ?24)";
constexpr const char* kInsertTeamStep =
    "INSERT INTO team_steps (trial_id, step, time, explored_fraction, frontier_cells, known_cells, landmarks_mapped, "
    "slam_matched, slam_new, slam_rejected, nis, nis_dof, nees, nees_dof, assoc_true, assoc_false, assoc_missed, "
    "assoc_duplicates, landmarks_rejected_full) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19)";
constexpr const char* kInsertEvent =
    "INSERT INTO events (trial_id, seq, step, robot, type, data_json) VALUES (?1, ?2, ?3, ?4, ?5, ?6)";
constexpr const char* kInsertGrid =
    "INSERT OR REPLACE INTO grids (trial_id, step, origin_x, origin_y, resolution, width, height, encoding, data) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)";
constexpr const char* kInsertLandmark =
    "INSERT INTO landmarks (trial_id, landmark_id, true_id, x, y, z, cov_xx, cov_xy, cov_xz, cov_yy, cov_yz, cov_zz) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)";

constexpr const char* kTrialColumns =
    "trial_id, scenario_name, scenario_hash, planner, slam, robots, seed, config_json, code_version, status, "
    "termination, reason, metrics_json, started_at, finished_at, steps";

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  return fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}.{:03d}Z", tm.tm_year + 1900, tm.tm_mon + 1,
                     tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms % 1000));
}

// the seed is a uint64; SQLite integers are int64, so it is stored bit-cast (two's complement)
std::int64_t seed_to_sql(std::uint64_t seed) { return static_cast<std::int64_t>(seed); }
std::uint64_t seed_from_sql(std::int64_t value) { return static_cast<std::uint64_t>(value); }

std::string compress_states(const std::vector<std::uint8_t>& states) {
  uLongf size = compressBound(static_cast<uLong>(states.size()));
  std::string out(size, '\0');
  // best speed: cell states are long runs, which level 1 already squeezes well
  const int rc = compress2(reinterpret_cast<Bytef*>(out.data()), &size, states.data(),
                           static_cast<uLong>(states.size()), Z_BEST_SPEED);
  if (rc != Z_OK) throw std::runtime_error(fmt::format("zlib: compress failed ({})", rc));
  out.resize(size);
  return out;
}

std::vector<std::uint8_t> decompress_states(std::string_view data, std::size_t cells) {
  std::vector<std::uint8_t> out(cells);
  uLongf size = static_cast<uLongf>(cells);
  const int rc = uncompress(out.data(), &size, reinterpret_cast<const Bytef*>(data.data()),
                            static_cast<uLong>(data.size()));
  if (rc != Z_OK || size != cells)
    throw std::runtime_error(fmt::format("zlib: grid blob is corrupt ({}, {} of {} cells)", rc, size, cells));
  return out;
}

// percent-encodes a path for a "file:" URI
std::string file_uri(const std::string& path, const char* query) {
  std::string uri = "file:";
  for (const unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~')
      uri += static_cast<char>(c);
    else
      uri += fmt::format("%{:02X}", c);
  }
  return uri + query;
}

struct Probe {
  std::int64_t application_id = 0;
  std::int64_t user_version = 0;
  std::int64_t objects = 0;  // tables, indices, ... in sqlite_schema
};

Probe probe(sqlite::Database& db) {
  Probe p;
  p.application_id = db.query_int64("PRAGMA application_id");
  p.user_version = db.query_int64("PRAGMA user_version");
  p.objects = db.query_int64("SELECT count(*) FROM sqlite_schema");
  return p;
}

bool is_empty(const Probe& p) { return p.application_id == 0 && p.user_version == 0 && p.objects == 0; }

// the FNV-1a state of a content digest; values are fed in a fixed byte order
struct Digest {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  void bytes(const void* data, std::size_t size) { hash = fnv1a64(data, size, hash); }
  void u64(std::uint64_t value) {
    std::uint8_t le[8];
    for (int i = 0; i < 8; ++i) le[i] = static_cast<std::uint8_t>(value >> (8 * i));
    bytes(le, 8);
  }
  void tag(char c) { bytes(&c, 1); }
  void text(std::string_view s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
};

void put_pose(sqlite::Statement& s, int first, const Pose2& p) {
  s.bind(first, p.x);
  s.bind(first + 1, p.y);
  s.bind(first + 2, p.theta);
}

Pose2 get_pose(const sqlite::Statement& s, int first) {
  return {s.column_double(first), s.column_double(first + 1), s.column_double(first + 2)};
}

// the upper triangle (00 01 02 11 12 22) of a symmetric 3x3 matrix
void put_upper(sqlite::Statement& s, int first, const Eigen::Matrix3d& m) {
  s.bind(first, m(0, 0));
  s.bind(first + 1, m(0, 1));
  s.bind(first + 2, m(0, 2));
  s.bind(first + 3, m(1, 1));
  s.bind(first + 4, m(1, 2));
  s.bind(first + 5, m(2, 2));
}

Eigen::Matrix3d get_upper(const sqlite::Statement& s, int first) {
  const double a = s.column_double(first), b = s.column_double(first + 1), c = s.column_double(first + 2);
  const double d = s.column_double(first + 3), e = s.column_double(first + 4), f = s.column_double(first + 5);
  Eigen::Matrix3d m;
  m << a, b, c, b, d, e, c, e, f;
  return m;
}

// writes one trial; rows wait in memory and go to the file in short batched transactions
class StoreRecorder final : public TrialRecorder {
 public:
  StoreRecorder(sqlite::Database& db, std::string path, bool& active) : db_(db), path_(std::move(path)), active_(active) {
    assert(!active_ && "one recorder at a time per Store");
    active_ = true;
    steps_.reserve(kFlushSteps);
  }
  ~StoreRecorder() override { active_ = false; }  // unfinished: rows stay, status stays 'running'

  void begin(const TrialInfo& info) override {
    assert(!begun_);
    trial_id_ = info.trial_id;
    guarded("begin", [&] { write_begin(info); });
    begun_ = true;
  }

  void record_step(const StepRecord& record) override {
    assert(begun_ && !finished_);
    steps_.push_back(record);
    if (steps_.size() >= kFlushSteps) guarded("write steps", [&] { flush(); });
  }

  void record_grid(int step, const GridGeometry& geometry, const std::vector<std::uint8_t>& states) override {
    assert(begun_ && !finished_);
    assert(states.size() == static_cast<std::size_t>(geometry.size()));
    grids_.push_back({step, geometry, compress_states(states)});
    grid_bytes_ += grids_.back().data.size();
    if (grid_bytes_ >= kFlushGridBytes) guarded("write a grid", [&] { flush(); });
  }

  void record_landmarks(const std::vector<LandmarkEstimate>& landmarks) override {
    assert(begun_ && !finished_);
    landmarks_ = landmarks;  // the final map: a later call replaces an earlier one
    has_landmarks_ = true;
  }

  void finish(const TrialResult& result) override {
    assert(begun_ && !finished_);
    assert(result.status == "finished" || result.status == "failed");
    guarded("finish", [&] { write_finish(result); });
    finished_ = true;
  }

 private:
  struct GridRow {
    int step;
    GridGeometry geometry;
    std::string data;  // zlib
  };

  // A write that fails (a full disk, a read-only file, a lock held too long) leaves no half
  // trial: what this recorder had committed of it is deleted, and RecorderError says so. Should
  // the delete fail as well, the trial stays 'running', which every reader leaves out and the
  // next run replaces.
  template <class Write> void guarded(const char* what, Write&& write) {
    try {
      write();
    } catch (const RecorderError&) {
      throw;  // already says what is wrong (a trial stored completed), and must not delete it
    } catch (const std::runtime_error& e) {
      std::string cleanup = "its rows were removed";
      try {
        discard();
      } catch (const std::exception& second) {
        cleanup = fmt::format("it stays 'running' (removing it failed too: {})", second.what());
      }
      throw RecorderError(fmt::format("store {}: cannot {} trial {}: {}; {}, rerun to record it", path_, what,
                                      trial_id_, e.what(), cleanup));
    }
  }

  void discard() {
    sqlite::Transaction txn(db_);
    for (const char* table : kTrialTables) {
      sqlite::Statement& del = db_.cached(fmt::format("DELETE FROM {} WHERE trial_id = ?1", table));
      del.bind(1, trial_id_);
      del.run();
    }
    txn.commit();
  }

  void write_begin(const TrialInfo& info) {
    sqlite::Transaction txn(db_);
    {
      sqlite::Statement& status = db_.cached("SELECT status FROM trials WHERE trial_id = ?1");
      status.bind(1, trial_id_);
      if (status.step()) {
        const std::string existing = status.column_text(0);
        status.reset();
        if (existing != "running")
          throw RecorderError(fmt::format("store: trial {} is already stored as {}", trial_id_, existing));
        // left by a killed process: replace it whole
        for (const char* table : kTrialTables) {
          sqlite::Statement& del = db_.cached(fmt::format("DELETE FROM {} WHERE trial_id = ?1", table));
          del.bind(1, trial_id_);
          del.run();
        }
      }
      status.reset();
    }
    sqlite::Statement& trial = db_.cached(kInsertTrial);
    trial.bind(1, info.trial_id);
    trial.bind(2, info.scenario_name);
    trial.bind(3, info.scenario_hash);
    trial.bind(4, info.scenario_content);
    trial.bind(5, info.planner);
    trial.bind(6, info.slam);
    trial.bind(7, info.robots);
    trial.bind(8, seed_to_sql(info.seed));
    trial.bind(9, info.config_json);
    trial.bind(10, info.code_version);
    trial.bind(11, utc_now());
    trial.run();
    sqlite::Statement& start = db_.cached(kInsertStart);
    for (std::size_t i = 0; i < info.start_poses.size(); ++i) {
      start.bind(1, trial_id_);
      start.bind(2, static_cast<int>(i));
      put_pose(start, 3, info.start_poses[i]);
      start.run();
    }
    txn.commit();
  }

  void write_finish(const TrialResult& result) {
    sqlite::Transaction txn(db_);
    write_buffered();
    if (has_landmarks_) {
      sqlite::Statement& del = db_.cached("DELETE FROM landmarks WHERE trial_id = ?1");
      del.bind(1, trial_id_);
      del.run();
      sqlite::Statement& insert = db_.cached(kInsertLandmark);
      for (const LandmarkEstimate& l : landmarks_) {
        insert.bind(1, trial_id_);
        insert.bind(2, l.id);
        insert.bind(3, l.true_id);
        insert.bind(4, l.position.x());
        insert.bind(5, l.position.y());
        insert.bind(6, l.position.z());
        put_upper(insert, 7, l.covariance);
        insert.run();
      }
    }
    sqlite::Statement& update = db_.cached(
        "UPDATE trials SET status = ?2, termination = ?3, reason = ?4, metrics_json = ?5, steps = ?6, "
        "finished_at = ?7 WHERE trial_id = ?1");
    update.bind(1, trial_id_);
    update.bind(2, result.status);
    update.bind(3, result.termination);
    update.bind(4, result.reason);
    update.bind(5, result.to_json().dump());
    update.bind(6, steps_written_);
    update.bind(7, utc_now());
    update.run();
    txn.commit();
  }

  void flush() {
    sqlite::Transaction txn(db_);
    write_buffered();
    txn.commit();
  }

  // inside a transaction: every buffered row, with statements prepared once per connection
  void write_buffered() {
    sqlite::Statement& robot = db_.cached(kInsertRobotStep);
    sqlite::Statement& team = db_.cached(kInsertTeamStep);
    sqlite::Statement& event = db_.cached(kInsertEvent);
    // counters advance only once the batch is written, so a failed batch can be retried
    std::int64_t seq = next_event_seq_;
    for (const StepRecord& record : steps_) {
      const TeamStepRecord& t = record.team;
      for (std::size_t i = 0; i < record.robots.size(); ++i) {
        const RobotStepRecord& r = record.robots[i];
        robot.bind(1, trial_id_);
        robot.bind(2, t.step);
        robot.bind(3, static_cast<int>(i));
        put_pose(robot, 4, r.true_pose);
        put_pose(robot, 7, r.estimated_pose);
        put_upper(robot, 10, r.pose_covariance);
        robot.bind(16, r.command.v);
        robot.bind(17, r.command.w);
        robot.bind(18, static_cast<int>(r.has_goal));
        robot.bind(19, r.goal.x());
        robot.bind(20, r.goal.y());
        robot.bind(21, r.laser_hits);
        robot.bind(22, r.observations);
        robot.bind(23, static_cast<int>(r.collided));
        robot.bind(24, r.behaviour);
        robot.run();
      }
      team.bind(1, trial_id_);
      team.bind(2, t.step);
      team.bind(3, t.time);
      team.bind(4, t.explored_fraction);
      team.bind(5, t.frontier_cells);
      team.bind(6, t.known_cells);
      team.bind(7, t.landmarks_mapped);
      team.bind(8, t.slam.matched);
      team.bind(9, t.slam.new_landmarks);
      team.bind(10, t.slam.rejected);
      team.bind(11, t.slam.nis);
      team.bind(12, t.slam.nis_dof);
      team.bind(13, t.nees);
      team.bind(14, t.nees_dof);
      team.bind(15, t.slam.true_matches);
      team.bind(16, t.slam.false_matches);
      team.bind(17, t.slam.missed_matches);
      team.bind(18, t.slam.duplicates);
      team.bind(19, t.slam.capacity_rejected);
      team.run();
      for (const Event& e : record.events) {
        event.bind(1, trial_id_);
        event.bind(2, seq++);
        event.bind(3, e.step);
        event.bind(4, e.robot);
        event.bind(5, e.type);
        event.bind(6, e.data.dump());
        event.run();
      }
    }
    if (!grids_.empty()) {
      sqlite::Statement& grid = db_.cached(kInsertGrid);
      for (const GridRow& g : grids_) {
        grid.bind(1, trial_id_);
        grid.bind(2, g.step);
        grid.bind(3, g.geometry.origin_x);
        grid.bind(4, g.geometry.origin_y);
        grid.bind(5, g.geometry.resolution);
        grid.bind(6, g.geometry.width);
        grid.bind(7, g.geometry.height);
        grid.bind(8, kGridEncoding);
        grid.bind_blob(9, g.data.data(), g.data.size());
        grid.run();
      }
    }
    // cleared only once written: a failed batch throws before this and the transaction rolls back
    next_event_seq_ = seq;
    steps_written_ += static_cast<int>(steps_.size());
    steps_.clear();
    grids_.clear();
    grid_bytes_ = 0;
  }

  sqlite::Database& db_;
  std::string path_;
  bool& active_;
  std::string trial_id_;
  bool begun_ = false;
  bool finished_ = false;
  std::vector<StepRecord> steps_;
  std::vector<GridRow> grids_;
  std::size_t grid_bytes_ = 0;
  std::vector<LandmarkEstimate> landmarks_;
  bool has_landmarks_ = false;
  std::int64_t next_event_seq_ = 0;
  int steps_written_ = 0;
};

}  // namespace

// What the file system says against writing a store (a read-only mount, file modes), or empty:
// SQLite reports these only as "unable to open" or, later, "readonly database".
std::string unwritable_reason(const std::string& path) {
  const std::filesystem::path file(path);
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  if (::access(path.c_str(), F_OK) == 0 && ::access(path.c_str(), W_OK) != 0) return std::strerror(errno);
  if (::access(dir.c_str(), W_OK) != 0) return std::strerror(errno);
  return {};
}

InputError read_only_store(const SourceLocation& where, const std::string& reason) {
  return InputError(where, fmt::format("is read-only ({}: the file, its directory or its file system cannot be "
                                       "written); record into another --db, or make it writable",
                                       reason));
}

struct Store::Impl {
  std::string path;
  OpenMode mode = OpenMode::kReadOnly;
  std::unique_ptr<sqlite::Database> db;
  bool recorder_active = false;
};

std::unique_ptr<Store> Store::open(const std::string& path, OpenMode mode) {
  const SourceLocation where{path, 0, 0};
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->mode = mode;
  const bool writable = mode == OpenMode::kReadWrite;
  const int flags = writable ? (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) : SQLITE_OPEN_READONLY;
  try {
    impl->db = std::make_unique<sqlite::Database>(path, flags);
  } catch (const sqlite::Error& e) {
    if (writable)
      if (const std::string reason = unwritable_reason(path); !reason.empty()) throw read_only_store(where, reason);
    throw InputError(where, fmt::format("cannot open the store: {}", e.what()));
  }
  impl->db->busy_timeout(kBusyTimeoutMs);

  Probe p;
  try {
    p = probe(*impl->db);
  } catch (const sqlite::Error& e) {
    const int primary = e.code() & 0xff;
    if (primary == SQLITE_NOTADB) throw InputError(where, "is not a SQLite database (so not an explora store)");
    if (writable) {
      if (const std::string reason = unwritable_reason(path); !reason.empty()) throw read_only_store(where, reason);
      throw InputError(where, fmt::format("cannot read the store: {}", e.what()));
    }
    // a read-only WAL file whose -shm cannot be created (read-only directory, say): open it as
    // immutable, which skips locking and the WAL (a checkpointed store loses nothing)
    try {
      impl->db = std::make_unique<sqlite::Database>(file_uri(path, "?immutable=1"),
                                                    SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
      p = probe(*impl->db);
    } catch (const sqlite::Error&) {
      throw InputError(where, fmt::format("cannot read the store: {}", e.what()));
    }
  }

  try {
    if (is_empty(p) && writable) {
      // WAL cannot be switched inside a transaction; a network file system may refuse it, and
      // then the default rollback journal stays (docs/schema.md: keep stores on local disk)
      impl->db->exec("PRAGMA journal_mode = WAL");
      sqlite::Transaction txn(*impl->db);
      // another process may have created it meanwhile
      if (is_empty(probe(*impl->db))) {
        impl->db->exec(kSchemaSql);
        impl->db->exec(fmt::format("PRAGMA application_id = {}; PRAGMA user_version = {}", kStoreApplicationId,
                                   kStoreSchemaVersion));
      }
      txn.commit();
      p = probe(*impl->db);
    }
  } catch (const sqlite::Error& e) {
    throw InputError(where, fmt::format("cannot create the store: {}", e.what()));
  }

  if (is_empty(p)) throw InputError(where, "is an empty file, not an explora store");
  if (p.application_id != kStoreApplicationId)
    throw InputError(where, fmt::format("is not an explora store (application_id 0x{:08x}, expected 0x{:08x})",
                                        static_cast<std::uint32_t>(p.application_id),
                                        static_cast<std::uint32_t>(kStoreApplicationId)));
  if (p.user_version > kStoreSchemaVersion)
    throw InputError(where, fmt::format("was written by a newer explora (schema {}); this build reads schema {}",
                                        p.user_version, kStoreSchemaVersion));
  if (p.user_version != kStoreSchemaVersion)
    throw InputError(where, fmt::format("has an unknown schema version {}; this build reads schema {}",
                                        p.user_version, kStoreSchemaVersion));

  // SQLite opens a file it may not write read-only without a word; recording would then fail
  // at the first trial, so say it now
  if (writable && sqlite3_db_readonly(impl->db->handle(), "main") == 1) {
    const std::string reason = unwritable_reason(path);
    throw read_only_store(where, reason.empty() ? "SQLite opened it read-only" : reason);
  }
  impl->db->exec("PRAGMA foreign_keys = ON");
  if (writable) impl->db->exec("PRAGMA synchronous = NORMAL");
  return std::unique_ptr<Store>(new Store(std::move(impl)));
}

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Store::~Store() { assert(!impl_->recorder_active && "a recorder outlives its Store"); }

const std::string& Store::path() const { return impl_->path; }

std::unique_ptr<TrialRecorder> Store::make_recorder() {
  assert(impl_->mode == OpenMode::kReadWrite && "recording needs a store opened read-write");
  return std::make_unique<StoreRecorder>(*impl_->db, impl_->path, impl_->recorder_active);
}

bool Store::has_completed_trial(const std::string& trial_id) const {
  sqlite::Statement& s =
      impl_->db->cached("SELECT 1 FROM trials WHERE trial_id = ?1 AND status IN ('finished', 'failed')");
  s.bind(1, trial_id);
  const bool found = s.step();
  s.reset();
  return found;
}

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
  while (s.step()) out.push_back(read_trial(s));
  return out;
}

std::optional<StoredTrial> Store::trial(const std::string& trial_id) const {
  sqlite::Statement& s = impl_->db->cached(fmt::format("SELECT {} FROM trials WHERE trial_id = ?1", kTrialColumns));
  s.bind(1, trial_id);
  std::optional<StoredTrial> out;
  if (s.step()) out = read_trial(s);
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

std::string Store::content_digest(const std::string& trial_id) const {
  if (!trial(trial_id)) throw InputError(SourceLocation{impl_->path, 0, 0}, "trial_id", trial_id, "no such trial in the store");
  // every table of the trial in a fixed order; wall-clock times and the code version are left out
  // so that two runs of the same inputs digest equal
  static const std::string kQueries[] = {
      "SELECT trial_id, scenario_name, scenario_hash, scenario_content, planner, slam, robots, seed, config_json, "
      "status, termination, reason, metrics_json, steps FROM trials WHERE trial_id = ?1",
      "SELECT * FROM trial_starts WHERE trial_id = ?1 ORDER BY robot",
      "SELECT * FROM robot_steps WHERE trial_id = ?1 ORDER BY step, robot",
      "SELECT * FROM team_steps WHERE trial_id = ?1 ORDER BY step",
      "SELECT * FROM events WHERE trial_id = ?1 ORDER BY seq",
      "SELECT * FROM grids WHERE trial_id = ?1 ORDER BY step",
      "SELECT * FROM landmarks WHERE trial_id = ?1 ORDER BY landmark_id",
  };
  Digest d;
  for (const std::string& sql : kQueries) {
    sqlite::Statement& s = impl_->db->cached(sql);
    s.bind(1, trial_id);
    const int columns = s.column_count();
    d.tag('T');
    for (int c = 0; c < columns; ++c) d.text(s.column_name(c));
    while (s.step()) {
      d.tag('R');
      for (int c = 0; c < columns; ++c) {
        switch (s.column_type(c)) {
          case SQLITE_INTEGER:
            d.tag('i');
            d.u64(static_cast<std::uint64_t>(s.column_int64(c)));
            break;
          case SQLITE_FLOAT: {
            // by bit pattern: -0.0 and 0.0, or two NaN payloads, are different values here
            const double value = s.column_double(c);
            std::uint64_t bits;
            std::memcpy(&bits, &value, sizeof bits);
            d.tag('f');
            d.u64(bits);
            break;
          }
          case SQLITE_TEXT:
            d.tag('s');
            d.text(s.column_bytes(c));
            break;
          case SQLITE_BLOB:
            d.tag('b');
            d.text(s.column_bytes(c));
            break;
          default:
            d.tag('n');
            break;
        }
      }
    }
  }
  return fmt::format("{:016x}", d.hash);
}

Store::MergeCounts Store::merge_from(const std::string& shard_path) {
  assert(impl_->mode == OpenMode::kReadWrite && "merging needs a store opened read-write");
  assert(!impl_->recorder_active && "merging while recording");
  const SourceLocation where{shard_path, 0, 0};
  std::error_code ec;
  if (std::filesystem::equivalent(shard_path, impl_->path, ec))
    throw InputError(where, "is the store being merged into; a store cannot be merged into itself");
  // the checks of open(): an explora store of this schema version, else InputError naming it
  Store::open(shard_path, OpenMode::kReadOnly);

  sqlite::Database& db = *impl_->db;
  {
    sqlite::Statement attach = db.prepare("ATTACH DATABASE ?1 AS shard");
    attach.bind(1, shard_path);
    try {
      attach.run();
    } catch (const sqlite::Error& e) {
      throw InputError(where, fmt::format("cannot attach the shard: {}", e.what()));
    }
  }
  // detached after the transaction below has committed or rolled back
  struct Detach {
    sqlite::Database& db;
    ~Detach() {
      try {
        db.exec("DETACH DATABASE shard");
      } catch (const sqlite::Error&) {
      }
    }
  } detach{db};
  // checked again on the attached file itself: it is the one being read
  const std::int64_t version = db.query_int64("PRAGMA shard.user_version");
  if (db.query_int64("PRAGMA shard.application_id") != kStoreApplicationId || version != kStoreSchemaVersion)
    throw InputError(where, fmt::format("has schema version {}; this build merges schema {} only", version,
                                        kStoreSchemaVersion));

  MergeCounts counts;
  sqlite::Transaction txn(db);
  counts.incomplete = static_cast<int>(db.query_int64("SELECT count(*) FROM shard.trials WHERE status = 'running'"));
  counts.already_present = static_cast<int>(db.query_int64(
      "SELECT count(*) FROM shard.trials AS s JOIN main.trials AS m USING (trial_id) "
      "WHERE s.status IN ('finished', 'failed') AND m.status IN ('finished', 'failed')"));
  db.exec("DROP TABLE IF EXISTS temp.merge_ids; CREATE TEMP TABLE merge_ids (trial_id TEXT PRIMARY KEY)");
  db.exec("INSERT INTO temp.merge_ids SELECT trial_id FROM shard.trials WHERE status IN ('finished', 'failed') "
          "AND trial_id NOT IN (SELECT trial_id FROM main.trials WHERE status IN ('finished', 'failed'))");
  counts.merged = db.changes();
  try {
    // a trial left 'running' here gives way to the shard's completed one
    for (const char* table : kTrialTables)
      db.exec(fmt::format("DELETE FROM main.{} WHERE trial_id IN (SELECT trial_id FROM temp.merge_ids)", table));
    // parents first (foreign keys); columns by name, as this build's tables have them
    for (auto it = std::rbegin(kTrialTables); it != std::rend(kTrialTables); ++it) {
      sqlite::Statement info = db.prepare("SELECT name FROM pragma_table_info(?1, 'main') ORDER BY cid");
      info.bind(1, *it);
      std::string columns;
      while (info.step()) columns += (columns.empty() ? "" : ", ") + info.column_text(0);
      db.exec(fmt::format("INSERT INTO main.{0} ({1}) SELECT {1} FROM shard.{0} "
                          "WHERE trial_id IN (SELECT trial_id FROM temp.merge_ids)",
                          *it, columns));
    }
  } catch (const sqlite::Error& e) {
    throw InputError(where, fmt::format("its rows do not fit this store: {}", e.what()));
  }
  db.exec("DROP TABLE temp.merge_ids");
  txn.commit();
  return counts;
}

}  // namespace explora
