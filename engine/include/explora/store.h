// The SQLite store: the spine every other part reads. Every step of every trial is written here
// (docs/schema.md); render/ and report/ read it through the read-only half of this API only.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "explora/trial.h"

namespace explora {

/// Schema version kept in PRAGMA user_version; a file with another version is refused.
inline constexpr int kStoreSchemaVersion = 2;  // 2: association counts per team step
/// application_id marks the file as an explora store ('EXPL').
inline constexpr int kStoreApplicationId = 0x4558504c;

enum class OpenMode { kReadWrite, kReadOnly };

struct StoredTrial {
  std::string trial_id;
  std::string scenario_name;
  std::string scenario_hash;
  std::string planner;
  std::string slam;
  int robots = 0;
  std::uint64_t seed = 0;
  std::string config_json;
  std::string code_version;
  std::string status;       // running | finished | failed
  std::string termination;  // done | step_cap | stuck | error
  std::string reason;
  std::string metrics_json;  // TrialResult::to_json
  std::string started_at;    // ISO 8601 UTC
  std::string finished_at;
  int steps = 0;
  std::string store_path;    // the file it was read from, for messages (not a column)

  /// The typed read-back of the stored result: status, termination, reason and steps from their
  /// columns, the metrics from metrics_json (TrialMetrics::visit; a metric an older build did not
  /// record reads as TrialResult::from_json says). Throws InputError naming the store and the
  /// trial when metrics_json is not JSON of that shape.
  TrialResult result() const;
  /// The stored configuration (config_from_json). Throws InputError naming the store and the
  /// trial when config_json is not a configuration this build can read.
  TrialConfig config() const;
};

struct StoredRobotStep {
  int step = 0;
  int robot = 0;
  RobotStepRecord record;
};

struct StoredTeamStep {
  TeamStepRecord record;
};

struct StoredEvent {
  int step = 0;
  int robot = -1;
  std::string type;
  std::string data_json;
};

struct StoredGrid {
  int step = 0;
  GridGeometry geometry;
  std::vector<std::uint8_t> states;  // CellState per cell, decompressed
};

/// One SQLite file of trials (docs/schema.md). One Store object serves one thread at a time;
/// several Stores (threads or processes) may share a file.
class Store {
 public:
  /// Opens (and in read-write mode creates) a store. Throws InputError naming the file when it is
  /// not an explora store, has another schema version, or cannot be opened.
  static std::unique_ptr<Store> open(const std::string& path, OpenMode mode);
  ~Store();

  const std::string& path() const;
  /// A recorder that writes one trial in batched transactions. A trial that was left 'running'
  /// by an earlier, killed process under the same id is replaced; begin() throws
  /// std::runtime_error when the id is already stored finished or failed (check
  /// has_completed_trial first). One recorder at a time per Store, and the Store outlives it.
  std::unique_ptr<TrialRecorder> make_recorder();

  /// True when a trial with this id is stored as finished or failed.
  bool has_completed_trial(const std::string& trial_id) const;
  std::vector<StoredTrial> trials() const;
  std::optional<StoredTrial> trial(const std::string& trial_id) const;
  /// The scenario text the trial ran on (TrialInfo::scenario_content), for replay; nullopt when
  /// no such trial is stored.
  std::optional<std::string> scenario_content(const std::string& trial_id) const;
  std::vector<Pose2> start_poses(const std::string& trial_id) const;
  std::vector<StoredRobotStep> robot_steps(const std::string& trial_id) const;
  std::vector<StoredTeamStep> team_steps(const std::string& trial_id) const;
  std::vector<StoredEvent> events(const std::string& trial_id) const;
  std::vector<StoredGrid> grids(const std::string& trial_id) const;
  std::vector<LandmarkEstimate> landmarks(const std::string& trial_id) const;
  /// FNV-1a digest over every recorded row of a trial except wall-clock times: equal digests mean
  /// the same recorded trial (the determinism tests compare these). 16 hex digits; throws
  /// InputError when no such trial is stored.
  std::string content_digest(const std::string& trial_id) const;

  /// What merge_from did, in trials.
  struct MergeCounts {
    int merged = 0;           // copied from the shard
    int already_present = 0;  // completed here already: skipped, never duplicated
    int incomplete = 0;       // still 'running' in the shard: skipped
  };
  /// Copies every completed trial of another store (a campaign shard) that this one lacks, with
  /// all its rows, in one transaction (ATTACH + INSERT ... SELECT); merging twice changes
  /// nothing. A trial left 'running' here is replaced by the shard's completed one. Throws
  /// InputError naming the shard when it is not an explora store of this schema version, or is
  /// this very file.
  MergeCounts merge_from(const std::string& shard_path);

 private:
  struct Impl;
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace explora
