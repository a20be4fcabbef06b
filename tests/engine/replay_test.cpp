// Replaying a SLAM back end on MRCLAM-format data: a synthetic noise-free team written as real
// dataset files (the filter must recover it almost exactly, and records a trial that the store,
// the configuration reader and the scenario parser accept, the same bits twice), the explora
// command on those files, and the real dataset 6 where ../shared/data/mrclam_dataset6 exists.
#include "explora/replay.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "explora/config.h"
#include "explora/error.h"
#include "explora/scenario.h"
#include "explora/store.h"
#include "support/shared_data.h"

namespace explora {
namespace {

namespace fs = std::filesystem;

constexpr double kT0 = 1000.0;       // s, first ground-truth sample of the synthetic data
constexpr double kDuration = 60.0;   // s
constexpr int kBarcodeOfSubject[21] = {0, 5, 14, 41, 32, 23, 63, 81, 7, 70, 45, 27, 18, 54, 61, 90, 36, 16, 9, 72, 25};

// true pose of synthetic robot r at time t: a circle of radius v / w, exactly
Pose2 synthetic_pose(int r, double t) {
  const double v = 0.1, w = 0.1 + 0.02 * r, th0 = 0.5 * r;
  const double x0 = 0.8 * r, y0 = 0.0, s = t - kT0;
  return {x0 + v / w * (std::sin(th0 + w * s) - std::sin(th0)), y0 - v / w * (std::cos(th0 + w * s) - std::cos(th0)),
          wrap_angle(th0 + w * s)};
}

Eigen::Vector2d synthetic_landmark(int subject) {
  const int i = subject - 6;
  return {-1.5 + 1.5 * (i % 5), -2.0 + 2.0 * (i / 5)};
}

// the five robots of the synthetic team as MRCLAM files: exact odometry at 50 Hz, ground truth
// at 100 Hz, exact range and bearing every 0.5 s to landmarks within 5 m and 1 rad, plus a
// robot sighting and an unknown barcode that the reader must drop
void write_synthetic_dataset(const fs::path& dir) {
  fs::create_directories(dir);
  {
    std::ofstream out(dir / "Barcodes.dat");
    out << "# a\n# b\n# c\n# d\n";
    for (int s = 1; s <= 20; ++s) out << fmt::format("{:3d} \t{:4d} \r\n", s, kBarcodeOfSubject[s]);
  }
  {
    std::ofstream out(dir / "Landmark_Groundtruth.dat");
    out << "# a\n# b\n# c\n# d\n";
    for (int s = 6; s <= 20; ++s)
      out << fmt::format("{:3d} \t {:.8f} \t {:.8f} \t 0.0001 \t 0.0001 \r\n", s, synthetic_landmark(s).x(),
                         synthetic_landmark(s).y());
  }
  for (int r = 0; r < kMrclamRobots; ++r) {
    const std::string stem = "Robot" + std::to_string(r + 1) + "_";
    std::ofstream odo(dir / (stem + "Odometry.dat")), gt(dir / (stem + "Groundtruth.dat")),
        meas(dir / (stem + "Measurement.dat"));
    for (auto* f : {&odo, &gt, &meas}) *f << "# a\n# b\n# c\n# d\n";
    for (int k = 0; k <= 50 * static_cast<int>(kDuration); ++k)
      odo << fmt::format("{:.3f} \t {:.3f} \t {:.3f} \r\n", kT0 + 0.02 * k, 0.1, 0.1 + 0.02 * r);
    for (int k = 0; k <= 100 * static_cast<int>(kDuration); ++k) {
      const double t = kT0 + 0.01 * k;
      const Pose2 p = synthetic_pose(r, t);
      gt << fmt::format("{:.3f} \t {:.8f} \t {:.8f} \t {:.8f} \r\n", t, p.x, p.y, p.theta);
    }
    for (int k = 1; k <= 2 * static_cast<int>(kDuration); ++k) {
      const double t = kT0 + 0.5 * k;
      const Pose2 p = synthetic_pose(r, t);
      if (k == 3) meas << fmt::format("{:.3f} \t {} \t 1.0 \t 0.0 \r\n", t, kBarcodeOfSubject[(r + 1) % 5 + 1]);
      if (k == 4) meas << fmt::format("{:.3f} \t 43 \t 1.0 \t 0.0 \r\n", t);
      for (int s = 6; s <= 20; ++s) {
        const Eigen::Vector2d d = synthetic_landmark(s) - Eigen::Vector2d(p.x, p.y);
        const double range = d.norm(), bearing = wrap_angle(std::atan2(d.y(), d.x()) - p.theta);
        if (range < 5.0 && std::abs(bearing) < 1.0)
          meas << fmt::format("{:.3f} \t {} \t {:.6f} \t {:.6f} \r\n", t, kBarcodeOfSubject[s], range, bearing);
      }
    }
  }
}

class SyntheticReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("explora_replay_test_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    write_synthetic_dataset(*dir_ / "data");
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* SyntheticReplay::dir_ = nullptr;

TEST_F(SyntheticReplay, RecoversANoiseFreeTeam) {
  const MrclamDataset data = load_mrclam((*dir_ / "data").string());
  EXPECT_EQ(data.robots[0].robot_sightings, 1);
  EXPECT_EQ(data.robots[0].unknown_barcodes, 1);
  const ReplayResult out = replay_mrclam(data, ReplayConfig{});
  const TrialMetrics& m = out.result.metrics;
  EXPECT_EQ(out.result.status, "finished");
  EXPECT_DOUBLE_EQ(out.duration, kDuration);
  EXPECT_EQ(m.steps, 121);  // 0, 0.5, ..., 60 s
  EXPECT_EQ(m.landmarks_mapped, m.landmarks_seen);
  EXPECT_GE(m.landmarks_seen, 10);
  EXPECT_EQ(m.landmark_duplicates, 0);
  // exact data: what is left is the odometry's mid-point integration (under 1e-5 m here), the
  // 3-decimal time stamps and the linearisation of the first sightings
  EXPECT_LT(m.map_error_max_m, 0.01);
  ASSERT_EQ(out.robots.size(), 5u);
  for (const auto& r : out.robots) {
    EXPECT_LT(r.dead_reckoning_ate_rms_m, 1e-3);
    EXPECT_LT(r.ate_rms_m, 0.01);
    EXPECT_GT(r.sightings_used, 0);
    EXPECT_EQ(r.sightings_used, r.sightings);
  }
  // exact data against a covariance built for real data's noise: NEES far below its 3 dof
  EXPECT_LT(m.nees_mean, 0.5);
}

// the particle filter on the same exact data: every particle's pose and map stay at the truth
// to within the filter's own sampling noise (the motion noise it draws from, about 0.02 m/s
// over each 0.5 s between sightings)
TEST_F(SyntheticReplay, ParticleFilterRecoversANoiseFreeTeam) {
  const MrclamDataset data = load_mrclam((*dir_ / "data").string());
  for (const std::string association : {"known", "nn"}) {
    ReplayConfig config;
    config.backend = "pf";
    config.set_association(association);
    config.pf.particles = 50;
    const ReplayResult out = replay_mrclam(data, config);
    const TrialMetrics& m = out.result.metrics;
    ASSERT_EQ(out.result.status, "finished") << out.result.reason;
    EXPECT_EQ(out.info.slam, "pf");
    EXPECT_EQ(m.steps, 121);
    EXPECT_EQ(m.landmarks_mapped, m.landmarks_seen) << association;
    EXPECT_EQ(m.landmark_duplicates, 0) << association;
    EXPECT_LT(m.map_error_max_m, 0.1) << association;
    for (const auto& r : out.robots) {
      EXPECT_LT(r.ate_rms_m, 0.05) << association;
      // known ids use every sighting; maximum likelihood leaves out the rare one that falls
      // between the matching and the new-landmark gates of the best particle
      if (association == "known")
        EXPECT_EQ(r.sightings_used, r.sightings);
      else
        EXPECT_GE(r.sightings_used, 0.99 * r.sightings);
    }
    // the same seed, the same trial; another seed, another trial
    EXPECT_EQ(replay_mrclam(data, config).result.metrics.ate_rms_m, m.ate_rms_m);
    ReplayConfig other = config;
    other.seed = 2;
    EXPECT_NE(mrclam_trial_info(data, other).trial_id, out.info.trial_id);
  }
}

TEST_F(SyntheticReplay, DurationCutsTheReplay) {
  const MrclamDataset data = load_mrclam((*dir_ / "data").string());
  ReplayConfig config;
  config.duration = 10.0;
  const ReplayResult out = replay_mrclam(data, config);
  EXPECT_EQ(out.result.metrics.steps, 21);
  EXPECT_NE(out.result.reason.find("first 10.0 s"), std::string::npos) << out.result.reason;
  // another setting, another trial
  EXPECT_NE(out.info.trial_id, mrclam_trial_info(data, ReplayConfig{}).trial_id);
}

TEST_F(SyntheticReplay, RecordsATrialLikeAnyOtherTwiceTheSame) {
  const MrclamDataset data = load_mrclam((*dir_ / "data").string());
  std::string digest[2], id;
  for (int i = 0; i < 2; ++i) {
    auto store = Store::open((*dir_ / ("replay" + std::to_string(i) + ".db")).string(), OpenMode::kReadWrite);
    auto recorder = store->make_recorder();
    const ReplayResult out = replay_mrclam(data, ReplayConfig{}, recorder.get());
    id = out.info.trial_id;
    recorder.reset();
    const auto trial = store->trial(id);
    ASSERT_TRUE(trial.has_value());
    EXPECT_EQ(trial->status, "finished");
    EXPECT_EQ(trial->scenario_name, "mrclam-dataset6");
    EXPECT_EQ(trial->planner, "replay");
    EXPECT_EQ(trial->slam, "ekf");
    EXPECT_EQ(trial->robots, 5);
    EXPECT_EQ(store->robot_steps(id).size(), 121u * 5u);
    EXPECT_EQ(store->team_steps(id).size(), 121u);
    EXPECT_EQ(static_cast<int>(store->landmarks(id).size()), out.result.metrics.landmarks_mapped);
    // the metrics JSON carries the per-robot and dead-reckoning figures
    const auto metrics = nlohmann::json::parse(trial->metrics_json);
    EXPECT_EQ(metrics.at("ate_rms_per_robot_m").size(), 5u);
    EXPECT_EQ(metrics.at("dead_reckoning_ate_rms_per_robot_m").size(), 5u);
    EXPECT_TRUE(metrics.at("dead_reckoning_ate_rms_m").is_number());
    // what render and report read back: a valid scenario and a TrialConfig
    const Scenario scenario = parse_scenario(*store->scenario_content(id), "stored");
    EXPECT_EQ(scenario.landmarks.size(), 15u);
    ASSERT_EQ(scenario.starts.size(), 5u);
    EXPECT_NEAR(scenario.starts[2].x, synthetic_pose(2, kT0).x, 1e-6);
    EXPECT_EQ(config_from_json(nlohmann::json::parse(trial->config_json)).planner.name, "replay");
    // the replay's own settings, which a TrialConfig cannot hold
    const auto events = store->events(id);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.front().type, "REPLAY");
    EXPECT_EQ(nlohmann::json::parse(events.front().data_json).at("dataset_hash"), data.content_hash);
    digest[i] = store->content_digest(id);
  }
  EXPECT_EQ(digest[0], digest[1]);
}

TEST(ReplayConfig, OverridesAndValidation) {
  ReplayConfig c;
  apply_replay_override(c, "bearing_stddev=0.03");
  apply_replay_override(c, "ekf.association=nn");
  apply_replay_override(c, "pf.particles=20");
  apply_replay_override(c, "ekf.first_estimate_jacobians=false");
  EXPECT_DOUBLE_EQ(c.bearing_stddev, 0.03);
  EXPECT_EQ(c.ekf.association, "nn");
  EXPECT_EQ(c.pf.particles, 20);
  EXPECT_FALSE(c.ekf.first_estimate_jacobians);
  EXPECT_THROW(apply_replay_override(c, "ekf.joseph=maybe"), InputError);
  // the replay's own fields are not inside the back ends' sections
  EXPECT_THROW(apply_replay_override(c, "association=nn"), InputError);
  EXPECT_THROW(apply_replay_override(c, "bearing_stddev=abc"), InputError);
  EXPECT_THROW(apply_replay_override(c, "no_such_field=1"), InputError);
  EXPECT_THROW(apply_replay_override(c, "bearing_stddev"), InputError);
  // the back ends' own rules: here the one a new-landmark gate below the matching gate breaks
  c.ekf.new_landmark_quantile = 0.9;
  try {
    validate_replay_config(c);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "ekf.new_landmark_quantile");
  }
  c.ekf.new_landmark_quantile = 0.9999;
  c.pf.association = "jcbb";
  EXPECT_THROW(validate_replay_config(c), InputError);
  c = {};
  c.range_stddev = 0.0;
  EXPECT_THROW(validate_replay_config(c), InputError);
  EXPECT_EQ(replay_config_to_json(ReplayConfig{}).at("record_period"), 0.5);
}

// runs the explora command, returning its exit status and what it printed (stderr included)
int run_explora(const std::string& args, std::string& output) {
  const std::string cmd = std::string("\"") + EXPLORA_BINARY + "\" " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  output.clear();
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) output += buf;
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_F(SyntheticReplay, CommandRecordsPrintsAndReadsBack) {
  const std::string data = (*dir_ / "data").string(), db = (*dir_ / "cli.db").string();
  std::string out;
  ASSERT_EQ(run_explora("replay mrclam \"" + data + "\" --json --db \"" + db + "\"", out), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j.at("already_recorded"), false);
  EXPECT_EQ(j.at("scenario"), "mrclam-dataset6");
  EXPECT_LT(j.at("map_error_rms_m").get<double>(), 0.01);
  EXPECT_EQ(j.at("dead_reckoning_ate_rms_per_robot_m").size(), 5u);
  ASSERT_EQ(run_explora("replay mrclam \"" + data + "\" --json --db \"" + db + "\"", out), 0) << out;
  EXPECT_EQ(nlohmann::json::parse(out).at("already_recorded"), true);
  // the table names every robot and the dead-reckoning column
  ASSERT_EQ(run_explora("replay mrclam \"" + data + "\" --db \"" + db + "\"", out), 0) << out;
  EXPECT_NE(out.find("ATE dead r."), std::string::npos) << out;
  EXPECT_NE(out.find("team"), std::string::npos) << out;
  // the particle filter replays too, as its own trial; bad input exits 2
  ASSERT_EQ(run_explora("replay mrclam \"" + data + "\" --slam pf --duration 10 --set pf.particles=20 --json --db \"" + db + "\"", out),
            0) << out;
  EXPECT_EQ(nlohmann::json::parse(out).at("slam"), "pf");
  EXPECT_EQ(nlohmann::json::parse(out).at("already_recorded"), false);
  EXPECT_EQ(run_explora("replay mrclam \"" + data + "\" --slam ukf --db \"" + db + "\"", out), 2);
  EXPECT_EQ(run_explora("replay mrclam \"" + (*dir_ / "nowhere").string() + "\" --db \"" + db + "\"", out), 2);
  EXPECT_EQ(run_explora("replay mrclam \"" + data + "\" --set bearing_stddev=-1 --db \"" + db + "\"", out), 2);
}

// The real dataset 6, whole (1-4 s depending on load, most of it xz). Measured with the defaults
// (GCC 12, x86-64, RelWithDebInfo): landmark RMS 0.113 m (max 0.172), EKF ATE 0.17-0.27 m per
// robot against dead reckoning's 1.72-4.23 m, pose NEES 3.6 on average with 90% of the
// robot-steps inside the 95% bounds, 0.2-0.7% of the sightings left out by the outlier gate.
// The bounds below leave room for other compilers' rounding and for modest changes of the
// defaults, and still fail on what went wrong during development: no outlier gate (landmark
// RMS 2.6 m, NEES 790), the measurement or velocity noise at the raw residual spread (NEES 17),
// or nearest-neighbour association on these tight landmark clusters (1.9 m).
TEST(ReplayDataset6, JointEkfFarBetterThanDeadReckoning) {
  const fs::path dir = explora::testing::shared_data_dir() / "mrclam_dataset6";
  EXPLORA_REQUIRE_SHARED_DATA(fs::exists(dir / "Barcodes.dat"), "MRCLAM dataset 6 not found at " << dir.string());
  const MrclamDataset data = load_mrclam(dir.string());
  const ReplayResult out = replay_mrclam(data, ReplayConfig{});
  const TrialMetrics& m = out.result.metrics;
  ASSERT_EQ(out.result.status, "finished") << out.result.reason;
  EXPECT_NEAR(out.duration, 900.0, 1.0);
  EXPECT_EQ(m.landmarks_mapped, 15);
  EXPECT_EQ(m.landmark_duplicates, 0);
  EXPECT_LT(m.map_error_rms_m, 0.2);  // the goal is 0.4
  EXPECT_LT(m.map_error_max_m, 0.3);
  ASSERT_EQ(out.robots.size(), 5u);
  for (int r = 0; r < 5; ++r) {
    const ReplayRobotSummary& s = out.robots[r];
    EXPECT_LT(s.ate_rms_m, 0.4) << "robot " << r + 1;
    EXPECT_GT(s.dead_reckoning_ate_rms_m, 1.5) << "robot " << r + 1;
    EXPECT_LT(s.ate_rms_m, 0.25 * s.dead_reckoning_ate_rms_m) << "robot " << r + 1;
    EXPECT_LT(s.nees_mean, 8.0) << "robot " << r + 1;
    // the outlier gate leaves out under 1% of the sightings
    EXPECT_GT(s.sightings_used, 0.99 * s.sightings) << "robot " << r + 1;
  }
  EXPECT_LT(m.ate_rms_m, 0.3);
  EXPECT_GT(m.nees_mean, 1.0);
  EXPECT_LT(m.nees_mean, 6.0);
  EXPECT_GT(m.nees_in_bounds_fraction, 0.8);
}

// The real dataset 6 with the particle filter (100 particles for the team, FastSLAM 2.0, known
// ids, the same noise settings as the EKF). Measured figures: docs/replay.md.
TEST(ReplayDataset6, ParticleFilterFarBetterThanDeadReckoning) {
  const fs::path dir = explora::testing::shared_data_dir() / "mrclam_dataset6";
  EXPLORA_REQUIRE_SHARED_DATA(fs::exists(dir / "Barcodes.dat"), "MRCLAM dataset 6 not found at " << dir.string());
  const MrclamDataset data = load_mrclam(dir.string());
  ReplayConfig config;
  config.backend = "pf";
  const ReplayResult out = replay_mrclam(data, config);
  const TrialMetrics& m = out.result.metrics;
  ASSERT_EQ(out.result.status, "finished") << out.result.reason;
  EXPECT_EQ(m.landmarks_mapped, 15);
  EXPECT_EQ(m.landmark_duplicates, 0);
  // One replay is one draw from a wide spread: seeds 1-12 of the g++ -O3 build give a map RMS of
  // 0.19-1.05 m, a team ATE of 0.26-0.75 m (at most 0.27 of dead reckoning's, 2.83 m) and a robot's
  // ATE at most 0.44 of its dead reckoning (docs/replay.md), and a round-off change (another
  // compiler, another order of two sums) draws another outcome. So the bounds hold for the whole
  // spread, and still fail a filter that does not correct the odometry.
  EXPECT_LT(m.map_error_rms_m, 1.5);
  ASSERT_EQ(out.robots.size(), 5u);
  for (int r = 0; r < 5; ++r) {
    const ReplayRobotSummary& s = out.robots[r];
    EXPECT_LT(s.ate_rms_m, 0.6 * s.dead_reckoning_ate_rms_m) << "robot " << r + 1;
  }
  EXPECT_LT(m.ate_rms_m, 0.4 * m.dead_reckoning_ate_rms_m);
  EXPECT_LT(m.ate_rms_m, 1.0);
  EXPECT_GT(m.nees_mean, 0.5);
}

}  // namespace
}  // namespace explora
