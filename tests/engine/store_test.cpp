// The SQLite store: a synthetic trial written to a real file on disk and read back field by
// field, the running -> finished visibility rule, the digest, and refusal of foreign files.
#include "explora/store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "explora/error.h"
#include "explora/trial.h"
// sqlite.h is private to the engine; the test target does not see engine/src
#include "../../engine/src/sqlite.h"
#include "support/other_process.h"

namespace explora {
namespace {

constexpr int kSteps = 300;  // more than one batch of buffered steps
constexpr int kRobots = 2;

TrialInfo make_info(const std::string& id) {
  TrialInfo info;
  info.trial_id = id;
  info.scenario_name = "office";
  info.scenario_hash = "0123456789abcdef";
  info.scenario_content = "name: office\nwalls: []\n";
  info.planner = "nearest-frontier";
  info.slam = "ekf";
  info.robots = kRobots;
  info.seed = 0xfedcba9876543210ULL;  // above INT64_MAX: checks the bit-cast
  info.config_json = R"({"seed":1})";
  info.code_version = "0.1.0-test";
  info.start_poses = {{1.0, 2.0, 0.5}, {-3.25, 4.0, -1.5}};
  return info;
}

// values that are not round numbers, so a truncation or a swapped column shows
RobotStepRecord make_robot(int step, int robot) {
  const double k = step + 0.37 * robot;
  RobotStepRecord r;
  r.true_pose = {std::sin(k), std::cos(k) * 3.0, wrap_angle(k)};
  r.estimated_pose = {std::sin(k) + 1e-3, std::cos(k) * 3.0 - 2e-3, wrap_angle(k + 0.01)};
  Eigen::Matrix3d c;
  c << 0.1 + k * 1e-4, 0.011, -0.012, 0.011, 0.2 + k * 1e-5, 0.013, -0.012, 0.013, 0.03;
  r.pose_covariance = c;
  r.command = {0.35 * std::sin(k * 0.1), -0.25 * std::cos(k * 0.1)};
  r.has_goal = step % 3 != 0;
  r.goal = {k * 0.5, -k * 0.25};
  r.laser_hits = 100 + step % 200;
  r.observations = step % 5;
  r.collided = step % 17 == 0;
  r.behaviour = robot == 0 ? "explore" : "return";
  return r;
}

StepRecord make_step(int step) {
  StepRecord s;
  s.team.step = step;
  s.team.time = step * 0.5;
  s.team.explored_fraction = step / double(kSteps + 1);
  s.team.frontier_cells = 1000 - step;
  s.team.known_cells = 10 * step;
  s.team.landmarks_mapped = step / 10;
  s.team.slam = {step % 4, step % 2, step % 3, 1.0 / (step + 1), 2 * (step % 4)};
  for (int r = 0; r < kRobots; ++r) s.robots.push_back(make_robot(step, r));
  if (step % 25 == 0) {
    s.events.push_back(make_event(step, 0, "PLAN", {{"goal", {1.5, 2.5}}, {"score", step * 0.1}}));
    s.events.push_back(make_event(step, -1, "MODE", {{"mode", "explore"}}));
  }
  return s;
}

GridGeometry make_geometry() {
  GridGeometry g;
  g.origin_x = -1.5;
  g.origin_y = -2.25;
  g.resolution = 0.1;
  g.width = 40;
  g.height = 30;
  return g;
}

std::vector<std::uint8_t> make_states(int step) {
  std::vector<std::uint8_t> s(make_geometry().size());
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<std::uint8_t>((i * 7 + step) % 97 < 40 ? 0 : 1 + i % 2);
  return s;
}

std::vector<LandmarkEstimate> make_landmarks() {
  std::vector<LandmarkEstimate> out;
  for (int i = 0; i < 5; ++i) {
    LandmarkEstimate l;
    l.id = i;
    l.true_id = 100 + 3 * i;
    l.position = {i * 1.1, -i * 0.7, 0.3 + i * 0.01};
    l.covariance << 0.01 * (i + 1), 0.001, 0.002, 0.001, 0.02, 0.003, 0.002, 0.003, 0.04;
    out.push_back(l);
  }
  return out;
}

TrialResult make_result() {
  TrialResult r;
  r.status = "finished";
  r.termination = "done";
  r.reason = "no frontier left";
  r.metrics.steps = kSteps;
  r.metrics.explored_fraction = 0.97;
  return r;
}

// the whole synthetic trial; `tweak` may change one record before it is written
void write_trial(Store& store, const std::string& id, void (*tweak)(StepRecord&) = nullptr) {
  auto recorder = store.make_recorder();
  recorder->begin(make_info(id));
  for (int step = 1; step <= kSteps; ++step) {
    StepRecord s = make_step(step);
    if (tweak) tweak(s);
    recorder->record_step(s);
    if (step == 100 || step == 250) recorder->record_grid(step, make_geometry(), make_states(step));
  }
  recorder->record_landmarks(make_landmarks());
  recorder->finish(make_result());
}

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("explora-store-" + std::to_string(::getpid()) + "-" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
};

void expect_pose_eq(const Pose2& a, const Pose2& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta, b.theta);
}

// every field of the synthetic trial, compared exactly (SQLite keeps 8-byte doubles)
void expect_trial_read_back(const Store& store, const std::string& id) {
  const TrialInfo info = make_info(id);
  const auto trial = store.trial(id);
  ASSERT_TRUE(trial.has_value());
  EXPECT_EQ(trial->trial_id, id);
  EXPECT_EQ(trial->scenario_name, info.scenario_name);
  EXPECT_EQ(trial->scenario_hash, info.scenario_hash);
  EXPECT_EQ(trial->planner, info.planner);
  EXPECT_EQ(trial->slam, info.slam);
  EXPECT_EQ(trial->robots, kRobots);
  EXPECT_EQ(trial->seed, info.seed);
  EXPECT_EQ(trial->config_json, info.config_json);
  EXPECT_EQ(trial->code_version, info.code_version);
  EXPECT_EQ(trial->status, "finished");
  EXPECT_EQ(trial->termination, "done");
  EXPECT_EQ(trial->reason, "no frontier left");
  EXPECT_EQ(trial->metrics_json, make_result().to_json().dump());
  EXPECT_EQ(trial->steps, kSteps);
  EXPECT_EQ(trial->started_at.size(), 24u) << trial->started_at;  // 2024-01-02T03:04:05.678Z
  EXPECT_EQ(trial->started_at.back(), 'Z');
  EXPECT_GE(trial->finished_at, trial->started_at);
  EXPECT_EQ(store.scenario_content(id), info.scenario_content);
  EXPECT_TRUE(store.has_completed_trial(id));

  const auto starts = store.start_poses(id);
  ASSERT_EQ(starts.size(), 2u);
  for (int r = 0; r < kRobots; ++r) expect_pose_eq(starts[r], info.start_poses[r]);

  const auto robots = store.robot_steps(id);
  ASSERT_EQ(robots.size(), std::size_t(kSteps * kRobots));
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const int step = 1 + int(i) / kRobots, robot = int(i) % kRobots;
    SCOPED_TRACE(::testing::Message() << "step " << step << " robot " << robot);
    ASSERT_EQ(robots[i].step, step);
    ASSERT_EQ(robots[i].robot, robot);
    const RobotStepRecord want = make_robot(step, robot);
    const RobotStepRecord& got = robots[i].record;
    expect_pose_eq(got.true_pose, want.true_pose);
    expect_pose_eq(got.estimated_pose, want.estimated_pose);
    EXPECT_EQ(got.pose_covariance, want.pose_covariance);
    EXPECT_EQ(got.command.v, want.command.v);
    EXPECT_EQ(got.command.w, want.command.w);
    EXPECT_EQ(got.has_goal, want.has_goal);
    EXPECT_EQ(got.goal, want.goal);
    EXPECT_EQ(got.laser_hits, want.laser_hits);
    EXPECT_EQ(got.observations, want.observations);
    EXPECT_EQ(got.collided, want.collided);
    EXPECT_EQ(got.behaviour, want.behaviour);
  }

  const auto team = store.team_steps(id);
  ASSERT_EQ(team.size(), std::size_t(kSteps));
  for (int k = 0; k < kSteps; ++k) {
    const TeamStepRecord want = make_step(k + 1).team;
    const TeamStepRecord& got = team[k].record;
    EXPECT_EQ(got.step, want.step);
    EXPECT_EQ(got.time, want.time);
    EXPECT_EQ(got.explored_fraction, want.explored_fraction);
    EXPECT_EQ(got.frontier_cells, want.frontier_cells);
    EXPECT_EQ(got.known_cells, want.known_cells);
    EXPECT_EQ(got.landmarks_mapped, want.landmarks_mapped);
    EXPECT_EQ(got.slam.matched, want.slam.matched);
    EXPECT_EQ(got.slam.new_landmarks, want.slam.new_landmarks);
    EXPECT_EQ(got.slam.rejected, want.slam.rejected);
    EXPECT_EQ(got.slam.nis, want.slam.nis);
    EXPECT_EQ(got.slam.nis_dof, want.slam.nis_dof);
  }

  // events in step order, and within a step in the order they were emitted
  const auto events = store.events(id);
  std::vector<Event> want_events;
  for (int step = 1; step <= kSteps; ++step)
    for (const Event& e : make_step(step).events) want_events.push_back(e);
  ASSERT_EQ(events.size(), want_events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].step, want_events[i].step);
    EXPECT_EQ(events[i].robot, want_events[i].robot);
    EXPECT_EQ(events[i].type, want_events[i].type);
    EXPECT_EQ(nlohmann::json::parse(events[i].data_json), nlohmann::json::parse(want_events[i].data_json));
  }

  const auto grids = store.grids(id);
  ASSERT_EQ(grids.size(), 2u);
  EXPECT_EQ(grids[0].step, 100);
  EXPECT_EQ(grids[1].step, 250);
  for (const StoredGrid& g : grids) {
    EXPECT_EQ(g.geometry, make_geometry());
    EXPECT_EQ(g.states, make_states(g.step));
  }

  const auto landmarks = store.landmarks(id);
  const auto want_landmarks = make_landmarks();
  ASSERT_EQ(landmarks.size(), want_landmarks.size());
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    EXPECT_EQ(landmarks[i].id, want_landmarks[i].id);
    EXPECT_EQ(landmarks[i].true_id, want_landmarks[i].true_id);
    EXPECT_EQ(landmarks[i].position, want_landmarks[i].position);
    EXPECT_EQ(landmarks[i].covariance, want_landmarks[i].covariance);
  }
}

TEST_F(StoreTest, NewFileCarriesTheStoreMarks) {
  Store::open(file("s.db"), OpenMode::kReadWrite);
  sqlite::Database raw(file("s.db"), SQLITE_OPEN_READONLY);
  EXPECT_EQ(raw.query_int64("PRAGMA application_id"), kStoreApplicationId);
  EXPECT_EQ(raw.query_int64("PRAGMA user_version"), kStoreSchemaVersion);
  sqlite::Statement mode = raw.prepare("PRAGMA journal_mode");
  ASSERT_TRUE(mode.step());
  EXPECT_EQ(mode.column_text(0), "wal");
  EXPECT_EQ(raw.query_int64("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND sql LIKE '%STRICT%'"), 7);
}

TEST_F(StoreTest, RoundTripsEveryField) {
  auto store = Store::open(file("s.db"), OpenMode::kReadWrite);
  EXPECT_EQ(store->path(), file("s.db"));
  write_trial(*store, "00000000000000a1");
  expect_trial_read_back(*store, "00000000000000a1");
  EXPECT_EQ(store->trials().size(), 1u);
  EXPECT_FALSE(store->trial("nope").has_value());
  EXPECT_TRUE(store->robot_steps("nope").empty());
}

TEST_F(StoreTest, ReopensReadOnly) {
  std::string digest;
  {
    auto store = Store::open(file("s.db"), OpenMode::kReadWrite);
    write_trial(*store, "00000000000000a1");
    digest = store->content_digest("00000000000000a1");
  }
  std::filesystem::permissions(file("s.db"), std::filesystem::perms::owner_read | std::filesystem::perms::group_read);
  auto store = Store::open(file("s.db"), OpenMode::kReadOnly);
  expect_trial_read_back(*store, "00000000000000a1");
  EXPECT_EQ(store->content_digest("00000000000000a1"), digest);
}

TEST_F(StoreTest, DigestIsEqualForIdenticalWritesAndDiffersOnOneValue) {
  auto a = Store::open(file("a.db"), OpenMode::kReadWrite);
  auto b = Store::open(file("b.db"), OpenMode::kReadWrite);
  auto c = Store::open(file("c.db"), OpenMode::kReadWrite);
  auto d = Store::open(file("d.db"), OpenMode::kReadWrite);
  const std::string id = "00000000000000a1";
  write_trial(*a, id);
  write_trial(*b, id);
  // one integer of one robot on one step
  write_trial(*c, id, [](StepRecord& s) {
    if (s.team.step == 150) s.robots[1].laser_hits += 1;
  });
  // one double by one unit in the last place
  write_trial(*d, id, [](StepRecord& s) {
    if (s.team.step == 7) s.robots[0].true_pose.x = std::nextafter(s.robots[0].true_pose.x, 10.0);
  });
  const std::string digest = a->content_digest(id);
  EXPECT_EQ(digest.size(), 16u);
  EXPECT_EQ(digest.find_first_not_of("0123456789abcdef"), std::string::npos) << digest;
  EXPECT_EQ(b->content_digest(id), digest);
  EXPECT_NE(c->content_digest(id), digest);
  EXPECT_NE(d->content_digest(id), digest);
  EXPECT_THROW(a->content_digest("nope"), InputError);
}

TEST_F(StoreTest, UnfinishedRecorderLeavesARunningTrialThatIsReplaced) {
  auto store = Store::open(file("s.db"), OpenMode::kReadWrite);
  const std::string id = "00000000000000b2";
  {
    auto recorder = store->make_recorder();
    recorder->begin(make_info(id));
    for (int step = 1; step <= kSteps; ++step) recorder->record_step(make_step(step));
    // destroyed without finish, as by an exception
  }
  const auto trials = store->trials();
  ASSERT_EQ(trials.size(), 1u);
  EXPECT_EQ(trials[0].status, "running");
  EXPECT_TRUE(trials[0].finished_at.empty());
  EXPECT_FALSE(store->has_completed_trial(id));
  EXPECT_GT(store->robot_steps(id).size(), 0u);  // the flushed batch is there, marked running

  // a new run under the same id replaces every row of the old one
  {
    auto recorder = store->make_recorder();
    recorder->begin(make_info(id));
    for (int step = 1; step <= 50; ++step) recorder->record_step(make_step(step));
    TrialResult result = make_result();
    result.status = "failed";
    result.termination = "error";
    result.reason = "NaN pose";
    recorder->finish(result);
  }
  ASSERT_EQ(store->trials().size(), 1u);
  const auto trial = store->trial(id);
  EXPECT_EQ(trial->status, "failed");
  EXPECT_EQ(trial->termination, "error");
  EXPECT_EQ(trial->steps, 50);
  EXPECT_TRUE(store->has_completed_trial(id));
  EXPECT_EQ(store->robot_steps(id).size(), std::size_t(50 * kRobots));
  EXPECT_EQ(store->team_steps(id).size(), 50u);
  EXPECT_EQ(store->start_poses(id).size(), 2u);
}

// a second campaign on the same file took a live trial for one left by a killed process and
// deleted it under the first (2026-12-25); now the row names its recorder, and only a gone one's
// trial is replaced
TEST_F(StoreTest, ARunningTrialOfAnotherLiveProcessIsLeftToIt) {
  const std::string id = "00000000000000d4";
  testing::OtherProcess other([&] {
    // the store and the recorder are held until the process is killed
    Store::open(file("s.db"), OpenMode::kReadWrite).release()->make_recorder().release()->begin(make_info(id));
  });
  ASSERT_GT(other.pid(), 0) << "the other process did not begin its trial";
  const pid_t child = other.pid();

  auto store = Store::open(file("s.db"), OpenMode::kReadWrite);
  {
    auto recorder = store->make_recorder();
    try {
      recorder->begin(make_info(id));
      ADD_FAILURE() << "a trial another live process records was replaced";
    } catch (const TrialBusyError& e) {
      EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(child)), std::string::npos) << e.what();
    }
  }
  const auto trial = store->trial(id);
  ASSERT_TRUE(trial.has_value()) << "the live process's row was removed";
  EXPECT_EQ(trial->status, "running");
  EXPECT_EQ(trial->reason.rfind("recording: pid " + std::to_string(child) + " on ", 0), 0u) << trial->reason;

  // once it is gone (killed, as by the OOM killer or a second Ctrl-C) its trial is replaced
  other.kill();
  {
    auto recorder = store->make_recorder();
    recorder->begin(make_info(id));
    for (int step = 1; step <= 10; ++step) recorder->record_step(make_step(step));
    recorder->finish(make_result());
  }
  EXPECT_EQ(store->trial(id)->status, "finished");
  EXPECT_EQ(store->trial(id)->reason, "no frontier left");
}

TEST_F(StoreTest, ATrialThisProcessRecordsIsLeftToItsRecorder) {
  const std::string id = "00000000000000e5";
  auto first_store = Store::open(file("s.db"), OpenMode::kReadWrite);
  auto second_store = Store::open(file("s.db"), OpenMode::kReadWrite);
  auto first = first_store->make_recorder();
  first->begin(make_info(id));
  {
    auto second = second_store->make_recorder();
    EXPECT_THROW(second->begin(make_info(id)), TrialBusyError);
  }
  EXPECT_EQ(second_store->trial(id)->status, "running") << "the second recorder removed the first's row";
  first.reset();  // destroyed unfinished, as by an exception: the row is left, and now replaced
  auto third = second_store->make_recorder();
  EXPECT_NO_THROW(third->begin(make_info(id)));
}

TEST_F(StoreTest, CompletedTrialIsNeverOverwritten) {
  auto store = Store::open(file("s.db"), OpenMode::kReadWrite);
  write_trial(*store, "00000000000000c3");
  auto recorder = store->make_recorder();
  EXPECT_THROW(recorder->begin(make_info("00000000000000c3")), std::runtime_error);
  recorder.reset();
  expect_trial_read_back(*store, "00000000000000c3");
}

TEST_F(StoreTest, AReaderSeesRunningUntilFinishCommits) {
  auto writer = Store::open(file("s.db"), OpenMode::kReadWrite);
  auto reader = Store::open(file("s.db"), OpenMode::kReadOnly);
  const std::string id = "00000000000000d4";
  auto recorder = writer->make_recorder();
  recorder->begin(make_info(id));
  for (int step = 1; step <= kSteps; ++step) recorder->record_step(make_step(step));
  EXPECT_EQ(reader->trial(id)->status, "running");
  EXPECT_FALSE(reader->has_completed_trial(id));
  EXPECT_LT(reader->team_steps(id).size(), std::size_t(kSteps));  // the last batch waits in memory
  recorder->finish(make_result());
  EXPECT_TRUE(reader->has_completed_trial(id));
  EXPECT_EQ(reader->team_steps(id).size(), std::size_t(kSteps));
}

TEST_F(StoreTest, NanValuesRoundTripAsNan) {
  auto store = Store::open(file("s.db"), OpenMode::kReadWrite);
  auto recorder = store->make_recorder();
  recorder->begin(make_info("00000000000000e5"));
  StepRecord s = make_step(1);
  s.team.slam.nis = std::numeric_limits<double>::quiet_NaN();
  s.robots[0].estimated_pose.x = std::numeric_limits<double>::quiet_NaN();
  recorder->record_step(s);
  recorder->finish(make_result());
  EXPECT_TRUE(std::isnan(store->team_steps("00000000000000e5")[0].record.slam.nis));
  EXPECT_TRUE(std::isnan(store->robot_steps("00000000000000e5")[0].record.estimated_pose.x));
}

TEST_F(StoreTest, GridBlobIsZlibOfTheCellStates) {
  auto store = Store::open(file("s.db"), OpenMode::kReadWrite);
  write_trial(*store, "00000000000000a1");
  sqlite::Database raw(file("s.db"), SQLITE_OPEN_READONLY);
  sqlite::Statement s = raw.prepare("SELECT step, encoding, width, height, data FROM grids ORDER BY step");
  int rows = 0;
  while (s.step()) {
    ++rows;
    EXPECT_EQ(s.column_text(1), "zlib-u8");
    const std::vector<std::uint8_t> blob = s.column_blob(4);
    std::vector<std::uint8_t> cells(std::size_t(s.column_int(2) * s.column_int(3)));
    uLongf size = cells.size();
    ASSERT_EQ(uncompress(cells.data(), &size, blob.data(), blob.size()), Z_OK);
    EXPECT_EQ(size, cells.size());
    EXPECT_EQ(cells, make_states(s.column_int(0)));
    EXPECT_LT(blob.size(), cells.size());  // it is compressed
  }
  EXPECT_EQ(rows, 2);
}

TEST_F(StoreTest, IntegrityCheckIsOkAfterWrites) {
  auto store = Store::open(file("s.db"), OpenMode::kReadWrite);
  write_trial(*store, "00000000000000a1");
  write_trial(*store, "00000000000000a2");
  sqlite::Database raw(file("s.db"), SQLITE_OPEN_READONLY);
  sqlite::Statement check = raw.prepare("PRAGMA integrity_check");
  ASSERT_TRUE(check.step());
  EXPECT_EQ(check.column_text(0), "ok");
  sqlite::Statement keys = raw.prepare("PRAGMA foreign_key_check");
  EXPECT_FALSE(keys.step());  // no orphan rows
}

// the message of the InputError that opening `path` throws
std::string open_error(const std::string& path, OpenMode mode) {
  try {
    Store::open(path, mode);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST_F(StoreTest, RefusesANewerSchema) {
  Store::open(file("s.db"), OpenMode::kReadWrite);
  const int newer = kStoreSchemaVersion + 1;
  sqlite::Database(file("s.db"), SQLITE_OPEN_READWRITE).exec("PRAGMA user_version = " + std::to_string(newer));
  for (const OpenMode mode : {OpenMode::kReadWrite, OpenMode::kReadOnly}) {
    const std::string message = open_error(file("s.db"), mode);
    EXPECT_NE(message.find(file("s.db")), std::string::npos) << message;
    EXPECT_NE(message.find("newer explora (schema " + std::to_string(newer) + ")"), std::string::npos) << message;
    EXPECT_NE(message.find("reads schema " + std::to_string(kStoreSchemaVersion)), std::string::npos) << message;
  }
}

TEST_F(StoreTest, RefusesTheSchemaBeforeAssociationCounts) {
  // schema 1 had no association columns in team_steps: its files are read by older builds only
  ASSERT_EQ(kStoreSchemaVersion, 2);
  Store::open(file("s.db"), OpenMode::kReadWrite);
  sqlite::Database(file("s.db"), SQLITE_OPEN_READWRITE).exec("PRAGMA user_version = 1");
  const std::string message = open_error(file("s.db"), OpenMode::kReadOnly);
  EXPECT_NE(message.find("schema version 1"), std::string::npos) << message;
}

TEST_F(StoreTest, RefusesAnUnknownOlderSchema) {
  Store::open(file("s.db"), OpenMode::kReadWrite);
  sqlite::Database(file("s.db"), SQLITE_OPEN_READWRITE).exec("PRAGMA user_version = 0");
  const std::string message = open_error(file("s.db"), OpenMode::kReadWrite);
  EXPECT_NE(message.find(file("s.db")), std::string::npos) << message;
  EXPECT_NE(message.find("schema version 0"), std::string::npos) << message;
}

TEST_F(StoreTest, RefusesAFileThatIsNotSqlite) {
  {
    std::ofstream out(file("notes.db"));
    for (int i = 0; i < 200; ++i) out << "this is a text file, line " << i << "\n";
  }
  const auto before = std::filesystem::file_size(file("notes.db"));
  for (const OpenMode mode : {OpenMode::kReadWrite, OpenMode::kReadOnly}) {
    const std::string message = open_error(file("notes.db"), mode);
    EXPECT_NE(message.find(file("notes.db")), std::string::npos) << message;
    EXPECT_NE(message.find("not a SQLite database"), std::string::npos) << message;
  }
  EXPECT_EQ(std::filesystem::file_size(file("notes.db")), before);  // left untouched
}

TEST_F(StoreTest, RefusesAForeignSqliteFile) {
  sqlite::Database(file("other.db"), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE)
      .exec("CREATE TABLE songs (title TEXT); INSERT INTO songs VALUES ('x')");
  for (const OpenMode mode : {OpenMode::kReadWrite, OpenMode::kReadOnly}) {
    const std::string message = open_error(file("other.db"), mode);
    EXPECT_NE(message.find(file("other.db")), std::string::npos) << message;
    EXPECT_NE(message.find("not an explora store"), std::string::npos) << message;
  }
}

TEST_F(StoreTest, ReadOnlyOpenOfAMissingOrEmptyFileThrows) {
  EXPECT_NE(open_error(file("missing.db"), OpenMode::kReadOnly).find(file("missing.db")), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(file("missing.db")));  // read-only never creates
  std::ofstream(file("empty.db")).close();
  EXPECT_NE(open_error(file("empty.db"), OpenMode::kReadOnly).find("empty"), std::string::npos);
}

}  // namespace
}  // namespace explora
