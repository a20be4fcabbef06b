// The store's TrialRecorder: one trial's rows, batched into short transactions.
#include <cassert>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <mutex>
#include <set>

#include "recording_owner.h"
#include "store_internal.h"

namespace explora::store_internal {
namespace {

// the trials this process's recorders have begun and not yet let go: a 'running' row of this
// process that is not among them was left by a recorder that could not remove it
std::mutex recording_mutex;
std::set<std::string> recording_here;

// writes one trial; rows wait in memory and go to the file in short batched transactions
class StoreRecorder final : public TrialRecorder {
 public:
  StoreRecorder(sqlite::Database& db, std::string path, bool& active) : db_(db), path_(std::move(path)), active_(active) {
    assert(!active_ && "one recorder at a time per Store");
    active_ = true;
    steps_.reserve(kFlushSteps);
  }
  ~StoreRecorder() override {  // unfinished: rows stay, status stays 'running'
    active_ = false;
    if (inserted_) {
      std::lock_guard lock(recording_mutex);
      recording_here.erase(trial_id_);
    }
  }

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
    if (!inserted_) return;  // the rows, if any, are another recorder's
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
      sqlite::Statement& status = db_.cached("SELECT status, reason, started_at FROM trials WHERE trial_id = ?1");
      status.bind(1, trial_id_);
      if (status.step()) {
        const std::string existing = status.column_text(0);
        const std::string reason = status.column_text(1);
        const std::string started = status.column_text(2);
        status.reset();
        if (existing != "running")
          throw RecorderError(fmt::format("store: trial {} is already stored as {}", trial_id_, existing));
        if (being_recorded(reason))
          throw TrialBusyError(fmt::format("store {}: trial {} is being recorded by a live process ({}, since {}); "
                                           "left to it: wait for it to end, or stop it and run again",
                                           path_, trial_id_, reason, started));
        // left by a killed process (or a recorder that could not remove it): replace it whole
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
    trial.bind(12, owner_text(this_process()));
    trial.run();
    sqlite::Statement& start = db_.cached(kInsertStart);
    for (std::size_t i = 0; i < info.start_poses.size(); ++i) {
      start.bind(1, trial_id_);
      start.bind(2, static_cast<int>(i));
      put_pose(start, 3, info.start_poses[i]);
      start.run();
    }
    txn.commit();
    inserted_ = true;
    std::lock_guard lock(recording_mutex);
    recording_here.insert(trial_id_);
  }

  // whether the 'running' row's owner (its reason) is recording it now: another live process on
  // this host, or a recorder of this process
  bool being_recorded(const std::string& reason) const {
    const std::optional<RecordingOwner> owner = parse_owner(reason);
    if (!owner) return false;
    if (is_other_live_process(*owner)) return true;
    const RecordingOwner self = this_process();
    if (owner->pid != self.pid || owner->start_ticks != self.start_ticks || owner->host != self.host) return false;
    std::lock_guard lock(recording_mutex);
    return recording_here.count(trial_id_) > 0;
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
        event.bind(6, e.data_json);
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
  bool inserted_ = false;  // this recorder wrote the trial's row (only then may it remove rows)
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

std::unique_ptr<TrialRecorder> make_store_recorder(sqlite::Database& db, std::string path, bool& active) {
  return std::make_unique<StoreRecorder>(db, std::move(path), active);
}

}  // namespace explora::store_internal
