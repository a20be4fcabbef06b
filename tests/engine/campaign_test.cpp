// Campaigns: parsing with located errors, deterministic expansion with stable ids, the worker
// pool (1 or 2 jobs, shards merged: the same recorded trials), failures recorded as failed,
// resuming after a stop or a killed process, and merging stores idempotently.
#include "explora/campaign.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <set>

#include "explora/store.h"
#include "explora/trial.h"
#include "explora/version.h"
#include "support/other_process.h"
#include "support/raw_sql.h"

namespace explora {
namespace {

namespace fs = std::filesystem;

// idles until step 3, then throws: a strategy that breaks mid-trial
class CrashingPlanner final : public Planner {
 public:
  void plan(const TeamView& view, Comms&, std::vector<RobotDirective>&, std::vector<Event>&) override {
    if (view.step >= 3) throw std::runtime_error("test-crash gave up");
  }
  bool finished() const override { return false; }
};

// Ground truth until step 5, then one corruption of what it exports: the trial must check it.
class CorruptingSlam final : public SlamBackend {
 public:
  enum class Fault { kNanPose, kInfiniteCovariance, kNotPositiveDefinite };
  explicit CorruptingSlam(Fault fault) : fault_(fault) {}
  std::string name() const override { return "test-corrupt"; }
  void initialize(const std::vector<Pose2>& starts) override {
    estimate_.poses = starts;
    estimate_.pose_covariances.assign(starts.size(), Eigen::Matrix3d::Identity() * 1e-4);
  }
  void step(const SlamStepInput& input) override {
    estimate_.poses = *input.oracle_poses;
    if (input.step < 5) return;
    if (fault_ == Fault::kNanPose) estimate_.poses[0].x = std::nan("");
    if (fault_ == Fault::kInfiniteCovariance) estimate_.pose_covariances[0](1, 1) = INFINITY;
    if (fault_ == Fault::kNotPositiveDefinite) {
      // symmetric, positive diagonal, but x and y more than perfectly correlated
      estimate_.pose_covariances[0] << 1e-2, 2e-2, 0, 2e-2, 1e-2, 0, 0, 0, 1e-3;
    }
  }
  const TeamEstimate& estimate() const override { return estimate_; }

 private:
  Fault fault_;
  TeamEstimate estimate_;
};

class CampaignTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // registered before any worker thread runs
    using Fault = CorruptingSlam::Fault;
    for (const auto& entry : {std::pair{"test-nan-pose", Fault::kNanPose}, std::pair{"test-inf-covariance", Fault::kInfiniteCovariance},
                              std::pair{"test-not-pd", Fault::kNotPositiveDefinite}}) {
      const Fault fault = entry.second;
      register_slam_backend({entry.first, "corrupts its estimate at step 5 (test)", [fault](const TrialConfig&) {
                               return std::make_unique<CorruptingSlam>(fault);
                             }});
    }
    register_planner({"test-crash", "throws at step 3 (test)", [](const TrialConfig&) {
                        return std::make_unique<CrashingPlanner>();
                      }});
    register_planner({"test-no-setup", "its factory throws (test)", [](const TrialConfig&) -> std::unique_ptr<Planner> {
                        throw std::runtime_error("test-no-setup cannot be built");
                      }});
  }

  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("explora_campaign_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string db(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

// small, nearest frontier, 1 and 2 robots, 2 seeds, a step cap: 4 quick trials
constexpr const char* kTiny = R"(name: tiny
scenarios: [small]
planners: [nearest-frontier]
slam: [none]
robots: [1, 2]
seeds: {count: 2}
sweep:
  simulation.max_steps: [60]
  recording.grid_every: [20]
)";

std::vector<TrialSpec> expand_text(const std::string& text) { return expand_campaign(parse_campaign(text, "c.yaml", "")); }

std::map<std::string, std::string> digests(const std::string& path) {
  auto store = Store::open(path, OpenMode::kReadOnly);
  std::map<std::string, std::string> out;
  for (const StoredTrial& t : store->trials()) out[t.trial_id] = store->content_digest(t.trial_id);
  return out;
}

std::string integrity(const std::string& path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &s, nullptr);
  std::string out = sqlite3_step(s) == SQLITE_ROW ? reinterpret_cast<const char*>(sqlite3_column_text(s, 0)) : "";
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

CampaignRunResult run(const std::vector<TrialSpec>& specs, const std::string& db, int jobs, int max_trials = -1) {
  CampaignRunOptions o;
  o.db_path = db;
  o.jobs = jobs;
  o.max_trials = max_trials;
  return run_campaign(specs, o);
}

TEST_F(CampaignTest, ExpandsTheCartesianProductInAFixedOrderWithStableIds) {
  const std::string text = R"(name: grid
scenarios: [small]
planners: [nearest-frontier, test-crash]
robots: [1, 2]
seeds: [7, 3]
sweep:
  simulation.max_steps: [50, 70]
)";
  const std::vector<TrialSpec> specs = expand_text(text);
  ASSERT_EQ(specs.size(), 2u * 2u * 2u * 2u);
  std::set<std::string> ids;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    EXPECT_EQ(specs[i].index, static_cast<int>(i));
    EXPECT_EQ(specs[i].trial_id, make_trial_id(*specs[i].scenario, specs[i].config));
    ids.insert(specs[i].trial_id);
  }
  EXPECT_EQ(ids.size(), specs.size());
  // seeds innermost in the listed order, then the sweep, then robots, then planners
  EXPECT_EQ(specs[0].config.seed, 7u);
  EXPECT_EQ(specs[1].config.seed, 3u);
  EXPECT_EQ(specs[0].config.simulation.max_steps, 50);
  EXPECT_EQ(specs[2].config.simulation.max_steps, 70);
  EXPECT_EQ(specs[2].overrides, std::vector<std::string>{"simulation.max_steps=70"});
  EXPECT_EQ(specs[4].config.robots, 2);
  EXPECT_EQ(specs[8].config.planner.name, "test-crash");

  // expanding again gives the same ids, in the same order
  const std::vector<TrialSpec> again = expand_text(text);
  for (std::size_t i = 0; i < specs.size(); ++i) EXPECT_EQ(again[i].trial_id, specs[i].trial_id);

  // the id `explora run small --robots 2 --seed 3 --set simulation.max_steps=70` computes
  const Scenario small = load_scenario("small");
  TrialConfig c;
  apply_scenario_defaults(c, small);
  c.planner.name = "nearest-frontier";
  c.robots = 2;
  c.seed = 3;
  apply_config_override(c, "simulation.max_steps=70");
  EXPECT_EQ(make_trial_id(small, c), specs[7].trial_id);
}

TEST_F(CampaignTest, SeedsCountMeansOneToK) {
  const auto specs = expand_text("name: s\nscenarios: [small]\nseeds: {count: 3}\n");
  ASSERT_EQ(specs.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(specs[i].config.seed, static_cast<std::uint64_t>(i + 1));
}

TEST_F(CampaignTest, PathsAreRelativeToTheCampaignFile) {
  fs::create_directories(dir_ / "sub");
  std::ofstream(dir_ / "sub" / "base.yaml") << "simulation:\n  max_steps: 33\n";
  fs::copy_file(fs::path(EXPLORA_SOURCE_DIR) / "scenarios" / "small.yaml", dir_ / "sub" / "mine.yaml");
  const std::string file = write("sub/c.yaml", "name: rel\nscenarios: [mine.yaml, blocks]\nconfig: base.yaml\n");
  const std::vector<TrialSpec> specs = expand_campaign(load_campaign(file));
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_EQ(specs[0].scenario->name, "small");
  EXPECT_EQ(specs[1].scenario->name, "blocks");
  EXPECT_EQ(specs[0].config.simulation.max_steps, 33);
  EXPECT_EQ(specs[1].config.simulation.max_steps, 33);
}

struct CampaignBadCase {
  const char* text;
  int line;
  int column;
  const char* key;
  const char* rule_part;
};

TEST_F(CampaignTest, BadFilesGivePreciseErrors) {
  const CampaignBadCase cases[] = {
      {"name: b\nscenarios: [small]\nplaners: [nearest-frontier]\n", 3, 1, "planers", "unknown key"},
      {"scenarios: [small]\n", 1, 1, "name", "is required"},
      {"name: b\n", 1, 1, "scenarios", "is required"},
      {"name: b\nscenarios: [small, nowhere.yaml]\n", 2, 20, "scenarios", "no such file"},
      {"name: b\nscenarios: [small]\nrobots: [1, 0]\n", 3, 13, "robots[1]", "integer >= 1"},
      {"name: b\nscenarios: [small]\nrobots: [1, 1]\n", 3, 13, "robots[1]", "listed twice"},
      {"name: b\nscenarios: [small]\nseeds: {count: 0}\n", 3, 16, "seeds.count", "[1, 100000]"},
      {"name: b\nscenarios: [small]\nseeds: {cnt: 2}\n", 3, 9, "seeds.cnt", "unknown key"},
      {"name: b\nscenarios: [small]\nseeds: [1, -2]\n", 3, 12, "seeds[1]", "non-negative"},
      {"name: b\nscenarios: [small]\nplanners: [nearest-frontier, no-such]\n", 3, 30, "planner.name", "must be one of"},
      {"name: b\nscenarios: [small]\nslam: [ekf, nope]\n", 3, 13, "slam.backend", "must be one of"},
      {"name: b\nscenarios: [small]\nsweep:\n  simulation.max_stepz: [5]\n", 4, 26, "simulation.max_stepz", "unknown key"},
      {"name: b\nscenarios: [small]\nsweep:\n  simulation.max_steps: [5, lots]\n", 4, 29, "simulation.max_steps", "integer"},
      {"name: b\nscenarios: [small]\nsweep:\n  simulation.max_steps: [-5]\n", 4, 26, "simulation.max_steps", ">= 0"},
      {"name: b\nscenarios: [small]\nsweep:\n  simulation.max_steps: 5\n", 4, 25, "sweep.simulation.max_steps", "non-empty list"},
      {"name: b\nscenarios: [small]\nconfig: missing.yaml\n", 3, 9, "config", "no such file"},
  };
  for (const CampaignBadCase& c : cases) {
    try {
      expand_text(c.text);
      ADD_FAILURE() << "accepted:\n" << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "c.yaml") << e.what();
      EXPECT_EQ(e.where().line, c.line) << e.what();
      EXPECT_EQ(e.where().column, c.column) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_NE(e.rule().find(c.rule_part), std::string::npos) << e.what();
    }
  }
  // a YAML syntax error, located
  try {
    expand_text("name: b\nscenarios: [small\n");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "c.yaml");
    EXPECT_GT(e.where().line, 0);
  }
  // two trials with the same inputs
  EXPECT_THROW(expand_text("name: b\nscenarios: [small]\nsweep: {simulation.dt: [0.5, 0.50]}\n"), InputError);
}

TEST_F(CampaignTest, ShardsSplitOnTheSpecIndex) {
  EXPECT_THROW(parse_shard("2/2"), InputError);
  EXPECT_THROW(parse_shard("1"), InputError);
  EXPECT_THROW(parse_shard("a/3"), InputError);
  EXPECT_THROW(parse_shard("1/0"), InputError);
  EXPECT_THROW(parse_shard("1/3x"), InputError);
  const Shard s = parse_shard("1/3");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 3);
  const auto specs = expand_text("name: s\nscenarios: [small]\nseeds: {count: 7}\n");
  std::set<std::string> all;
  for (int i = 0; i < 3; ++i)
    for (const TrialSpec& t : select_shard(specs, {i, 3})) {
      EXPECT_EQ(t.index % 3, i);
      EXPECT_TRUE(all.insert(t.trial_id).second);
    }
  EXPECT_EQ(all.size(), specs.size());
  EXPECT_EQ(select_shard(specs, {1, 3}).size(), 2u);
}

TEST_F(CampaignTest, OneTwoJobsAndMergedShardsRecordIdenticalTrials) {
  const std::vector<TrialSpec> specs = expand_text(kTiny);
  ASSERT_EQ(specs.size(), 4u);
  const CampaignRunResult one = run(specs, db("one.db"), 1);
  EXPECT_TRUE(one.complete());
  EXPECT_EQ(one.progress.finished, 4);
  const CampaignRunResult two = run(specs, db("two.db"), 2);
  EXPECT_TRUE(two.complete());
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(run(select_shard(specs, {i, 2}), db("shard" + std::to_string(i) + ".db"), 1).complete());
  auto merged = Store::open(db("merged.db"), OpenMode::kReadWrite);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(merged->merge_from(db("shard" + std::to_string(i) + ".db")).merged, 2);
  merged.reset();

  const auto a = digests(db("one.db"));
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(digests(db("two.db")), a);
  EXPECT_EQ(digests(db("merged.db")), a);
  for (const TrialSpec& s : specs) EXPECT_TRUE(a.count(s.trial_id)) << s.trial_id;
  EXPECT_EQ(integrity(db("merged.db")), "ok");

  // a rerun finds everything recorded and runs nothing
  const CampaignRunResult again = run(specs, db("two.db"), 2);
  EXPECT_EQ(again.progress.already_done, 4);
  EXPECT_EQ(again.progress.finished, 0);
  EXPECT_EQ(digests(db("two.db")), a);
}

TEST_F(CampaignTest, TheLastTrialsTakeTheCoresTheOthersFreedWithTheSameBits) {
  const std::vector<TrialSpec> specs = expand_text(R"(name: tail
scenarios: [small]
planners: [nearest-frontier]
slam: [ekf]
robots: [1, 3]
seeds: [5]
sweep:
  simulation.max_steps: [250]
)");
  ASSERT_EQ(specs.size(), 2u);
  const TrialSpec& single = specs[0];
  const TrialSpec& team = specs[1];
  ASSERT_EQ(team.config.robots, 3);
  std::atomic<int> running{2};
  const ResourceLimits base;
  const ResourceLimits shared = shared_core_limits(team, base, 2, running);
  EXPECT_EQ(shared.threads, 2);
  ASSERT_TRUE(shared.thread_share);
  EXPECT_EQ(shared.thread_share(), 1) << "two trials on two cores: one each";
  running = 1;
  EXPECT_EQ(shared.thread_share(), 2) << "the last trial takes the core the other freed";
  EXPECT_EQ(shared_core_limits(team, base, 8, running).threads, 3) << "no more threads than robots";
  EXPECT_FALSE(shared_core_limits(single, base, 2, running).thread_share) << "a single robot has nothing to share";
  EXPECT_FALSE(shared_core_limits(team, base, 1, running).thread_share);
  ResourceLimits tight;
  const double one_thread_mib = estimate_trial_memory(*team.scenario, team.config, 1).total_bytes() / (1024.0 * 1024.0);
  tight.memory_budget_mb = one_thread_mib + 0.01;
  EXPECT_FALSE(shared_core_limits(team, tight, 2, running).thread_share) << "a second thread would not fit the budget";

  // one job's worth of trials: both on two cores (the 3-robot one with two threads) or one
  // thread a trial record the same rows
  CampaignRunOptions o;
  o.jobs = 2;
  o.db_path = db("shared.db");
  ASSERT_TRUE(run_campaign(specs, o).complete());
  o.share_idle_cores = false;
  o.db_path = db("unshared.db");
  ASSERT_TRUE(run_campaign(specs, o).complete());
  const auto a = digests(db("unshared.db"));
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(digests(db("shared.db")), a);
}

TEST_F(CampaignTest, AFailingTrialIsRecordedAsFailedAndTheOthersFinish) {
  const std::vector<TrialSpec> specs = expand_text(R"(name: f
scenarios: [small]
planners: [test-crash, nearest-frontier, test-no-setup]
sweep: {simulation.max_steps: [40]}
)");
  ASSERT_EQ(specs.size(), 3u);
  const CampaignRunResult r = run(specs, db("f.db"), 2);
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.progress.finished, 1);
  EXPECT_EQ(r.progress.failed, 2);
  EXPECT_EQ(r.progress.errors, 0);
  auto store = Store::open(db("f.db"), OpenMode::kReadOnly);
  const StoredTrial crash = *store->trial(specs[0].trial_id);
  EXPECT_EQ(crash.status, "failed");
  EXPECT_NE(crash.reason.find("test-crash gave up"), std::string::npos) << crash.reason;
  EXPECT_EQ(store->trial(specs[1].trial_id)->status, "finished");
  const StoredTrial setup = *store->trial(specs[2].trial_id);
  EXPECT_EQ(setup.status, "failed");
  EXPECT_EQ(setup.termination, "error");
  EXPECT_NE(setup.reason.find("cannot be built"), std::string::npos) << setup.reason;
  EXPECT_EQ(setup.planner, "test-no-setup");
  // failed trials are completed: a rerun does not retry them
  EXPECT_EQ(run(specs, db("f.db"), 1).progress.already_done, 3);
}

TEST_F(CampaignTest, ANonFiniteOrNonPositiveDefiniteEstimateFailsThatTrialAtItsStepAndTheOthersFinish) {
  const std::vector<TrialSpec> specs = expand_text(R"(name: numerics
scenarios: [small]
slam: [test-nan-pose, none, test-inf-covariance, test-not-pd]
sweep: {simulation.max_steps: [40]}
)");
  ASSERT_EQ(specs.size(), 4u);
  const CampaignRunResult r = run(specs, db("n.db"), 2);
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.progress.finished, 1);
  EXPECT_EQ(r.progress.failed, 3);
  auto store = Store::open(db("n.db"), OpenMode::kReadOnly);
  const std::vector<std::pair<int, std::string>> expected = {
      {0, "step 5: estimated pose of robot 0 is not finite"},
      {2, "step 5: test-corrupt: pose covariance of robot 0 has a non-finite entry"},
      {3, "step 5: test-corrupt: pose covariance of robot 0 is not positive semi-definite (smallest eigenvalue -0.01, largest entry 0.02)"}};
  for (const auto& [index, reason] : expected) {
    const StoredTrial t = *store->trial(specs[index].trial_id);
    EXPECT_EQ(t.status, "failed") << index;
    EXPECT_EQ(t.termination, "error") << index;
    EXPECT_EQ(t.reason.rfind(reason, 0), 0u) << t.reason;
    EXPECT_EQ(t.steps, 4) << index;  // the steps recorded
    // every step before the failure is recorded, none after
    EXPECT_EQ(store->team_steps(specs[index].trial_id).size(), 4u) << index;
  }
  EXPECT_EQ(store->trial(specs[1].trial_id)->status, "finished");
  EXPECT_EQ(integrity(db("n.db")), "ok");
}

TEST_F(CampaignTest, ATrialOverTheMemoryBudgetIsRecordedAsFailedWithTheNumbersBeforeItStarts) {
  const std::vector<TrialSpec> specs = expand_text(R"(name: budget
scenarios: [small]
sweep: {simulation.max_steps: [40], grid.resolution: [0.1, 0.002]}
)");
  ASSERT_EQ(specs.size(), 2u);
  CampaignRunOptions o;
  o.db_path = db("b.db");
  o.jobs = 1;
  o.limits.memory_budget_mb = 256;
  const CampaignRunResult r = run_campaign(specs, o);
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.progress.finished, 1);
  EXPECT_EQ(r.progress.failed, 1);
  auto store = Store::open(db("b.db"), OpenMode::kReadOnly);
  const StoredTrial big = *store->trial(specs[1].trial_id);
  EXPECT_EQ(big.status, "failed");
  EXPECT_EQ(big.steps, 0);
  EXPECT_NE(big.reason.find("memory_budget_mb' = '256'"), std::string::npos) << big.reason;
  EXPECT_NE(big.reason.find("cells at 0.002 m"), std::string::npos) << big.reason;
  EXPECT_NE(big.reason.find("more than this budget"), std::string::npos) << big.reason;
  EXPECT_EQ(store->trial(specs[0].trial_id)->status, "finished");
}

TEST_F(CampaignTest, ACampaignOfMoreTrialsThanOneMayHoldIsRefusedBeforeExpanding) {
  std::string values;
  for (int i = 0; i < 400; ++i) values += (i ? ", " : "") + std::to_string(100 + i);
  try {
    expand_text("name: huge\nscenarios: [small]\nseeds: {count: 300}\nsweep:\n  simulation.max_steps: [" + values + "]\n");
    FAIL() << "a campaign of 120000 trials was expanded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expands into 120000 trials (1 scenarios x 1 planners x 1 slam x 1 team sizes x "
                                         "300 seeds x 400 sweep combinations), more than the 100000"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(CampaignTest, ResumesAfterAStopAndAKilledProcessWithEachTrialOnce) {
  const std::vector<TrialSpec> specs = expand_text(kTiny);
  // a stop after 1 trial
  const CampaignRunResult first = run(specs, db("r.db"), 1, 1);
  EXPECT_FALSE(first.complete());
  EXPECT_EQ(first.progress.finished, 1);
  // a stop flag set before the run: nothing starts
  std::atomic<bool> stop{true};
  CampaignRunOptions o;
  o.db_path = db("r.db");
  o.stop = &stop;
  EXPECT_EQ(run_campaign(specs, o).progress.finished, 0);
  // a process killed mid-trial leaves the trial 'running' with part of its rows
  {
    auto store = Store::open(db("r.db"), OpenMode::kReadWrite);
    Trial trial(*specs[2].scenario, specs[2].config);
    auto recorder = store->make_recorder();
    recorder->begin(trial.info());
    for (int i = 0; i < 5; ++i) trial.step(recorder.get());
    ASSERT_FALSE(store->has_completed_trial(specs[2].trial_id));
    ASSERT_EQ(store->trial(specs[2].trial_id)->status, "running");
  }
  const CampaignRunResult rest = run(specs, db("r.db"), 2);
  EXPECT_TRUE(rest.complete());
  EXPECT_EQ(rest.progress.already_done, 1);
  EXPECT_EQ(rest.progress.finished, 3);

  auto store = Store::open(db("r.db"), OpenMode::kReadOnly);
  const std::vector<StoredTrial> trials = store->trials();
  ASSERT_EQ(trials.size(), specs.size());
  for (const StoredTrial& t : trials) EXPECT_EQ(t.status, "finished") << t.trial_id;
  EXPECT_EQ(integrity(db("r.db")), "ok");
  // the resumed store holds what an uninterrupted run records
  run(specs, db("whole.db"), 1);
  EXPECT_EQ(digests(db("r.db")), digests(db("whole.db")));
}

// two campaigns on one file: a trial the other process is recording is left to it, counted, and
// its rows stay; the rest run (a second campaign once deleted a live trial under the first)
TEST_F(CampaignTest, ATrialAnotherLiveCampaignRecordsIsLeftToIt) {
  const std::vector<TrialSpec> specs = expand_text(kTiny);
  testing::OtherProcess other([&] {
    auto store = Store::open(db("r.db"), OpenMode::kReadWrite);
    auto* trial = new Trial(*specs[1].scenario, specs[1].config);  // held until the process is killed
    TrialRecorder* recorder = store.release()->make_recorder().release();
    recorder->begin(trial->info());
    for (int i = 0; i < 5; ++i) trial->step(recorder);
  });
  ASSERT_GT(other.pid(), 0) << "the other process did not begin its trial";
  const CampaignRunResult r = run(specs, db("r.db"), 2);
  other.kill();
  EXPECT_FALSE(r.complete());
  EXPECT_EQ(r.progress.elsewhere, 1);
  EXPECT_EQ(r.progress.finished, 3);
  EXPECT_EQ(r.progress.errors, 0) << (r.error_messages.empty() ? "" : r.error_messages[0]);
  {
    auto store = Store::open(db("r.db"), OpenMode::kReadOnly);
    ASSERT_TRUE(store->trial(specs[1].trial_id).has_value());
    EXPECT_EQ(store->trial(specs[1].trial_id)->status, "running");
  }
  // with the other process gone, a rerun replaces its trial and completes the campaign
  const CampaignRunResult rest = run(specs, db("r.db"), 1);
  EXPECT_TRUE(rest.complete());
  EXPECT_EQ(rest.progress.finished, 1);
  EXPECT_EQ(integrity(db("r.db")), "ok");
}

// Workers that find nothing to do (a stop already set) leave at once, while the others are still
// being started; the runner once read the count of workers left as its start loop's bound, started
// too few and waited for ever (about one run in 30 with 2 workers). A hang fails here after 20 s.
TEST_F(CampaignTest, WorkersThatLeaveAtOnceDoNotKeepTheRunWaiting) {
  const std::vector<TrialSpec> specs = expand_text(kTiny);
  std::atomic<bool> stop{true};
  for (int attempt = 0; attempt < 200; ++attempt) {
    CampaignRunOptions o;
    o.db_path = db("w.db");
    o.jobs = 4;
    o.stop = &stop;
    auto done = std::async(std::launch::async, [&] { return run_campaign(specs, o).progress.finished; });
    if (done.wait_for(std::chrono::seconds(20)) != std::future_status::ready) {
      ADD_FAILURE() << "run_campaign still waiting after 20 s (attempt " << attempt << ")";
      std::_Exit(1);  // the runner's thread cannot be joined
    }
    ASSERT_EQ(done.get(), 0);
  }
}

TEST_F(CampaignTest, ATrialSkippedOnResumeThatAnotherBuildRecordedIsReported) {
  const std::vector<TrialSpec> specs = expand_text(kTiny);
  run(specs, db("c.db"), 1, 2);
  {
    auto store = Store::open(db("c.db"), OpenMode::kReadOnly);
    ASSERT_EQ(store->trial(specs[0].trial_id)->code_version, code_version());
  }
  // as if the first trial had been recorded by an older build
  ASSERT_EQ(testing::execute_sql(db("c.db"), "UPDATE trials SET code_version = '0.0.9+gold' WHERE trial_id = '" +
                                                specs[0].trial_id + "'"),
            SQLITE_OK);
  const CampaignRunResult rest = run(specs, db("c.db"), 1);
  EXPECT_TRUE(rest.complete());
  EXPECT_EQ(rest.progress.already_done, 2);
  EXPECT_EQ(rest.skipped_from_other_code, (std::map<std::string, int>{{"0.0.9+gold", 1}}));
}

TEST_F(CampaignTest, MergeIsIdempotentSkipsRunningTrialsAndRefusesOtherSchemas) {
  const std::vector<TrialSpec> specs = expand_text(kTiny);
  run(specs, db("a.db"), 2);
  const auto a = digests(db("a.db"));
  // a shard with one trial left running by a killed process
  run(select_shard(specs, {0, 2}), db("s.db"), 1);
  {
    auto store = Store::open(db("s.db"), OpenMode::kReadWrite);
    Trial trial(*specs[1].scenario, specs[1].config);
    auto recorder = store->make_recorder();
    recorder->begin(trial.info());
  }
  auto out = Store::open(db("out.db"), OpenMode::kReadWrite);
  Store::MergeCounts c = out->merge_from(db("s.db"));
  EXPECT_EQ(c.merged, 2);
  EXPECT_EQ(c.incomplete, 1);
  EXPECT_EQ(out->trials().size(), 2u);
  c = out->merge_from(db("s.db"));
  EXPECT_EQ(c.merged, 0);
  EXPECT_EQ(c.already_present, 2);
  EXPECT_EQ(out->trials().size(), 2u);
  // a whole store on top: only the missing trials come in
  c = out->merge_from(db("a.db"));
  EXPECT_EQ(c.merged, 2);
  EXPECT_EQ(c.already_present, 2);
  out.reset();
  EXPECT_EQ(digests(db("out.db")), a);
  EXPECT_EQ(integrity(db("out.db")), "ok");

  // a 'running' trial in the target gives way to a shard's completed one
  {
    auto store = Store::open(db("partial.db"), OpenMode::kReadWrite);
    Trial trial(*specs[0].scenario, specs[0].config);
    auto recorder = store->make_recorder();
    recorder->begin(trial.info());
    for (int i = 0; i < 3; ++i) trial.step(recorder.get());
  }
  auto partial = Store::open(db("partial.db"), OpenMode::kReadWrite);
  EXPECT_EQ(partial->merge_from(db("a.db")).merged, 4);
  partial.reset();
  EXPECT_EQ(digests(db("partial.db")), a);

  // another schema version, a foreign file, a missing file, the store itself
  fs::copy_file(db("a.db"), db("v9.db"));
  ASSERT_EQ(testing::execute_sql(db("v9.db"), "PRAGMA user_version = 9"), SQLITE_OK);
  auto target = Store::open(db("t.db"), OpenMode::kReadWrite);
  for (const std::string& bad : {db("v9.db"), write("junk.db", "not a database at all, clearly"), db("none.db"), db("t.db")}) {
    try {
      target->merge_from(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, bad) << e.what();
    }
  }
  EXPECT_TRUE(target->trials().empty());
}

TEST_F(CampaignTest, SlurmScriptsRunShardsThenMergeAfterOk) {
  SlurmOptions o;
  o.explora_binary = "/opt/explora/bin/explora";
  o.campaign_file = "/data/my campaign.yaml";
  o.out_dir = "/scratch/out";
  o.job_name = "nightly";
  o.tasks = 3;
  o.cpus_per_task = 4;
  const SlurmScripts s = make_slurm_scripts(o);
  EXPECT_NE(s.array_sbatch.find("#SBATCH --array=0-2\n"), std::string::npos) << s.array_sbatch;
  EXPECT_NE(s.array_sbatch.find("#SBATCH --cpus-per-task=4"), std::string::npos);
  EXPECT_NE(s.array_sbatch.find("campaign run '/data/my campaign.yaml' --shard \"$SLURM_ARRAY_TASK_ID/3\""),
            std::string::npos)
      << s.array_sbatch;
  EXPECT_NE(s.array_sbatch.find("--db \"$DIR/shard-$SLURM_ARRAY_TASK_ID.db\""), std::string::npos);
  EXPECT_NE(s.merge_sbatch.find("db merge \"$DIR/campaign.db\""), std::string::npos) << s.merge_sbatch;
  EXPECT_NE(s.merge_sbatch.find("seq 0 2"), std::string::npos);
  EXPECT_NE(s.merge_sbatch.find("report \"$DIR/campaign.db\" -o \"$DIR/report\""), std::string::npos);
  EXPECT_NE(s.submit_sh.find("--dependency=afterok:\"$array\""), std::string::npos) << s.submit_sh;
  o.max_parallel = 2;
  EXPECT_NE(make_slurm_scripts(o).array_sbatch.find("#SBATCH --array=0-2%2\n"), std::string::npos);
}

TEST_F(CampaignTest, TheDemoCampaignListsTheSevenStrategies) {
  const Campaign demo = load_campaign(std::string(EXPLORA_SOURCE_DIR) + "/campaigns/demo.yaml");
  std::vector<std::string> names;
  for (const auto& p : demo.planners) names.push_back(p.value);
  EXPECT_EQ(names, (std::vector<std::string>{"nearest-frontier", "cost-utility", "reactive", "coordinated", "market",
                                             "integrated", "hybrid"}));
  ASSERT_EQ(demo.robots.size(), 2u);
  EXPECT_EQ(demo.robots[1].value, 3);
  EXPECT_EQ(demo.seeds.size(), 2u);
  ASSERT_EQ(demo.slam.size(), 1u);
  EXPECT_EQ(demo.slam[0].value, "ekf");
}

}  // namespace
}  // namespace explora
