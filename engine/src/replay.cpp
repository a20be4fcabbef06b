#include "explora/replay.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "explora/config.h"
#include "explora/error.h"
#include "explora/rng.h"
#include "explora/robot.h"
#include "explora/scenario.h"
#include "explora/version.h"
#include "association_metrics.h"
#include "slam/data_association.h"
#include "slam/ekf_slam.h"
#include "slam/fastslam.h"
#include "slam/measurement_model.h"

namespace explora {
namespace {

// writes each field of a ReplayConfig into JSON
struct ReplayJsonWriter {
  nlohmann::ordered_json& out;
  template <class T> void field(const char* name, T& value, const char*, const char*) { out[name] = value; }
  template <class S> void section(const char* name, S& sub) {
    ReplayJsonWriter w{out[name]};
    sub.visit(w);
  }
};

// sets the one field named `key` from text; `found` tells whether there was one
struct OverrideSetter {
  std::string key, value;
  bool found = false;
  void set(double& field) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE || !std::isfinite(v))
      throw InputError({"--set", 0, 0}, key, value, "must be a finite number");
    field = v;
  }
  void set(std::string& field) { field = value; }
  void set(bool& field) {
    if (value != "true" && value != "false") throw InputError({"--set", 0, 0}, key, value, "must be true or false");
    field = value == "true";
  }
  void set(int& field) {
    double v = 0.0;
    set(v);
    if (v != std::floor(v) || std::abs(v) > 1e9) throw InputError({"--set", 0, 0}, key, value, "must be an integer");
    field = static_cast<int>(v);
  }
  template <class T> void field(const char* name, T& member, const char*, const char*) {
    if (key != prefix + name) return;
    set(member);
    found = true;
  }
  template <class S> void section(const char* name, S& sub) {
    const std::string outer = prefix;
    prefix += std::string(name) + ".";
    sub.visit(*this);
    prefix = outer;
  }
  std::string prefix;  // of the section being visited, "ekf." say
};

// uncertainty of the interpolated ground truth: Vicon, interpolation and the offset between the
// robots' and Vicon's clocks (20 ms at 0.1 m/s and 0.3 rad/s)
constexpr double kGroundTruthStddev = 0.005;         // m
constexpr double kGroundTruthHeadingStddev = 0.005;  // rad

// a robot's stream state during the replay
struct RobotRun {
  double time = 0.0;  // s, Unix, the filter's and dead reckoning's pose time
  double v = 0.0;     // current odometry sample
  double w = 0.0;
  Pose2 dead_reckoning;
  // figures accumulated at the recorded steps with ground truth
  double ate_sum_sq = 0.0, dr_sum_sq = 0.0;
  long ate_samples = 0;
  double nees_sum = 0.0;
  long nees_samples = 0, nees_in_bounds = 0;
  double final_error = kNoValue;
  double path_length = 0.0;
  Pose2 last_true;
  bool has_last_true = false;
  int sightings = 0, sightings_used = 0;
  int observations_this_step = 0;
};

}  // namespace

void ReplayConfig::validate(Validator& check) const {
  check.one_of("backend", backend, {"ekf", "pf"});
  Validator e = check.nested("ekf");
  ekf.validate(e);
  Validator p = check.nested("pf");
  pf.validate(p);
  check.ge("seed", seed, 0);
  check.require(outlier_quantile > 0.0 && outlier_quantile <= 1.0, "outlier_quantile", Validator::str(outlier_quantile),
                "must be in (0, 1]");
  check.ge("v_stddev", v_stddev, 0.0);
  check.ge("v_stddev_per_v", v_stddev_per_v, 0.0);
  check.ge("w_stddev", w_stddev, 0.0);
  check.ge("w_stddev_per_w", w_stddev_per_w, 0.0);
  // the measurement covariance must be positive definite at every range
  check.gt("range_stddev", range_stddev, 0.0);
  check.ge("range_stddev_per_m", range_stddev_per_m, 0.0);
  check.gt("bearing_stddev", bearing_stddev, 0.0);
  check.gt("record_period", record_period, 0.0);
  check.ge("duration", duration, 0.0);
}

void ReplayConfig::set_association(const std::string& name) {
  ekf.association = name;
  pf.association = name == "nn" ? "ml" : name;
}

void validate_replay_config(const ReplayConfig& config) {
  Validator check;
  config.validate(check);
  if (!check.ok()) {
    const ConfigIssue& i = check.issues().front();
    throw InputError({"replay configuration", 0, 0}, i.field, i.value, i.rule);
  }
}

void apply_replay_override(ReplayConfig& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError({"--set", 0, 0}, assignment, "", "must read key=value");
  OverrideSetter setter{assignment.substr(0, eq), assignment.substr(eq + 1), false, ""};
  config.visit(setter);
  if (!setter.found) throw InputError({"--set", 0, 0}, setter.key, setter.value, "is not a replay field (docs/replay.md)");
}

nlohmann::ordered_json replay_config_to_json(const ReplayConfig& config) {
  nlohmann::ordered_json j;
  ReplayJsonWriter w{j};
  const_cast<ReplayConfig&>(config).visit(w);
  return j;
}

double mrclam_start_time(const MrclamDataset& data) {
  double t0 = -INFINITY;
  for (const auto& r : data.robots) t0 = std::max(t0, r.ground_truth.front().time);
  return t0;
}

std::string mrclam_scenario_yaml(const MrclamDataset& data, double start_time) {
  // bounds around every ground-truth position and landmark, 0.5 m out, on a 0.5 m raster
  double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY;
  auto grow = [&](double x, double y) {
    xmin = std::min(xmin, x);
    ymin = std::min(ymin, y);
    xmax = std::max(xmax, x);
    ymax = std::max(ymax, y);
  };
  for (const auto& r : data.robots)
    for (const auto& p : r.ground_truth) grow(p.pose.x, p.pose.y);
  for (const auto& l : data.landmarks) grow(l.position.x(), l.position.y());
  xmin = 0.5 * std::floor(2.0 * (xmin - 0.5));
  ymin = 0.5 * std::floor(2.0 * (ymin - 0.5));
  xmax = 0.5 * std::ceil(2.0 * (xmax + 0.5));
  ymax = 0.5 * std::ceil(2.0 * (ymax + 0.5));
  std::string y = "# UTIAS MRCLAM dataset 6 (Leung et al., IJRR 2011), as replayed by explora replay mrclam\n";
  y += "name: mrclam-dataset6\n";
  y += fmt::format("bounds: [{}, {}, {}, {}]\n", xmin, ymin, xmax, ymax);
  y += "walls:  # the arena's extent, not real walls\n";
  y += fmt::format("  - [{}, {}, {}, {}]\n", xmin, ymin, xmax, ymin);
  y += fmt::format("  - [{}, {}, {}, {}]\n", xmax, ymin, xmax, ymax);
  y += fmt::format("  - [{}, {}, {}, {}]\n", xmax, ymax, xmin, ymax);
  y += fmt::format("  - [{}, {}, {}, {}]\n", xmin, ymax, xmin, ymin);
  y += "landmarks:\n  points:  # id = subject - 6, Vicon\n";
  for (const auto& l : data.landmarks)
    y += fmt::format("    - [{:.8f}, {:.8f}, 0]  # subject {}\n", l.position.x(), l.position.y(), l.subject);
  y += "robots:\n  starts:  # ground truth at the first step\n";
  for (const auto& r : data.robots) {
    const Pose2 p = interpolate_pose(r.ground_truth, start_time);
    y += fmt::format("    - [{:.8f}, {:.8f}, {:.8f}]\n", p.x, p.y, p.theta);
  }
  return y;
}

namespace {

// the stored configuration: a TrialConfig (what render and report read) carrying the replay's
// team, record period and association
TrialConfig stored_config(const MrclamDataset& data, const ReplayConfig& config) {
  TrialConfig c;
  c.robots = static_cast<int>(data.robots.size());
  c.seed = config.backend == "pf" ? static_cast<std::uint64_t>(config.seed) : 0;
  c.simulation.dt = config.record_period;
  c.slam.backend = config.backend;
  c.slam.settings<EkfConfig>() = config.ekf;
  c.slam.settings<PfConfig>() = config.pf;
  c.planner.name = "replay";
  c.recording.grid_every = 0;
  return c;
}

nlohmann::ordered_json replay_event_data(const MrclamDataset& data, const ReplayConfig& config) {
  nlohmann::ordered_json j;
  j["format"] = "mrclam";
  j["dataset_hash"] = data.content_hash;
  j["replay"] = replay_config_to_json(config);
  return j;
}

}  // namespace

namespace {

// what the replay needs of a back end: both filters on the range-bearing model
class ReplayFilter {
 public:
  virtual ~ReplayFilter() = default;
  virtual void predict_velocity(int r, double v, double w, double dt, const Eigen::Matrix2d& q) = 0;
  /// With known association, leaves out the sightings whose NIS against their landmark exceeds
  /// `gate` (the dataset has range outliers of -0.5 m and more, 3-5 standard deviations);
  /// returns how many.
  virtual int drop_outliers(int r, std::vector<RangeBearingObservation>& batch, double gate) = 0;
  virtual SlamStepStats update(int r, const std::vector<RangeBearingObservation>& batch) = 0;
  virtual int landmarks() const = 0;
  virtual Pose2 pose(int r) const = 0;
  virtual Eigen::Matrix3d pose_covariance(int r) const = 0;
  virtual void landmark_estimates(std::vector<LandmarkEstimate>& out) const = 0;
  virtual std::string health_problem() const = 0;
};

class EkfReplay final : public ReplayFilter {
 public:
  EkfReplay(const ReplayConfig& config, const std::vector<Pose2>& starts) : ekf_(ekf_options(config.ekf)) {
    ekf_.initialize(starts);
  }
  void predict_velocity(int r, double v, double w, double dt, const Eigen::Matrix2d& q) override {
    ekf_.predict_velocity(r, v, w, dt, q);
  }
  int drop_outliers(int r, std::vector<RangeBearingObservation>& batch, double gate) override {
    if (ekf_.options().association != Association::kKnown) return 0;
    const auto match = ekf_.associate(r, batch).match;
    std::vector<RangeBearingObservation> kept;
    const Eigen::Vector3d xr(ekf_.pose(r).x, ekf_.pose(r).y, ekf_.pose(r).theta);
    const auto p = ekf_.covariance();
    const int n = ekf_.robots();
    int outliers = 0;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (match[i] >= 0) {
        const int l = 3 * n + 2 * match[i];
        const auto pred = RangeBearingModel::predict(xr, ekf_.landmark(match[i]));
        Eigen::Matrix<double, 2, 5> h;
        h << pred.h_r, pred.h_m;
        Eigen::Matrix<double, 5, 5> pj;
        pj << p.block<3, 3>(3 * r, 3 * r), p.block<3, 2>(3 * r, l), p.block<2, 3>(l, 3 * r), p.block<2, 2>(l, l);
        const Eigen::Matrix2d s = h * pj * h.transpose() + batch[i].covariance;
        const Eigen::Vector2d nu = RangeBearingModel::innovation({batch[i].range, batch[i].bearing}, pred.h);
        if (nu.dot(s.ldlt().solve(nu)) > gate) {
          ++outliers;
          continue;
        }
      }
      kept.push_back(batch[i]);
    }
    batch.swap(kept);
    return outliers;
  }
  SlamStepStats update(int r, const std::vector<RangeBearingObservation>& batch) override {
    const EkfUpdateStats s = ekf_.update(r, batch);
    return step_stats(s);
  }
  int landmarks() const override { return ekf_.landmarks(); }
  Pose2 pose(int r) const override { return ekf_.pose(r); }
  Eigen::Matrix3d pose_covariance(int r) const override { return ekf_.pose_covariance(r); }
  void landmark_estimates(std::vector<LandmarkEstimate>& out) const override {
    out.clear();
    for (int i = 0; i < ekf_.landmarks(); ++i)
      out.push_back({i, ekf_.landmark_true_id(i), RangeBearingModel::to_point(ekf_.landmark(i)),
                     RangeBearingModel::to_point_covariance(ekf_.landmark_covariance(i))});
  }
  std::string health_problem() const override { return ekf_.health_problem(); }

 private:
  JointEkf<RangeBearingModel> ekf_;
};

class PfReplay final : public ReplayFilter {
 public:
  PfReplay(const ReplayConfig& config, const std::vector<Pose2>& starts)
      : pf_(fastslam_options(config.pf), Rng::stream(static_cast<std::uint64_t>(config.seed), StreamKind::kSlam, 0).next_u64()) {
    pf_.initialize(starts);
  }
  void predict_velocity(int r, double v, double w, double dt, const Eigen::Matrix2d& q) override {
    pf_.predict_velocity(r, v, w, dt, q);
  }
  int drop_outliers(int r, std::vector<RangeBearingObservation>& batch, double gate) override {
    if (pf_.options().association != PfAssociation::kKnown) return 0;
    // against the cloud's pose and landmark moments (their cross-covariance left out)
    const Pose2 x = pf_.pose(r);
    const Eigen::Vector3d xr(x.x, x.y, x.theta);
    const Eigen::Matrix3d pr = pf_.pose_covariance(r);
    std::vector<RangeBearingObservation> kept;
    int outliers = 0;
    Eigen::Vector2d m;
    Eigen::Matrix2d pm;
    for (const RangeBearingObservation& o : batch) {
      const int j = pf_.known_index(o.landmark_id);
      if (j >= 0) {
        pf_.landmark(j, m, pm);
        const auto pred = RangeBearingModel::predict(xr, m);
        const Eigen::Matrix2d s = pred.h_r * pr * pred.h_r.transpose() + pred.h_m * pm * pred.h_m.transpose() + o.covariance;
        const Eigen::Vector2d nu = RangeBearingModel::innovation({o.range, o.bearing}, pred.h);
        if (nu.dot(s.ldlt().solve(nu)) > gate) {
          ++outliers;
          continue;
        }
      }
      kept.push_back(o);
    }
    batch.swap(kept);
    return outliers;
  }
  SlamStepStats update(int r, const std::vector<RangeBearingObservation>& batch) override {
    const SlamStepStats s = pf_.update(r, batch);
    pf_.resample_if_needed();
    return s;
  }
  int landmarks() const override { return pf_.landmarks(); }
  Pose2 pose(int r) const override { return pf_.pose(r); }
  Eigen::Matrix3d pose_covariance(int r) const override { return pf_.pose_covariance(r); }
  void landmark_estimates(std::vector<LandmarkEstimate>& out) const override { pf_.landmark_estimates(out); }
  std::string health_problem() const override { return pf_.health_problem(); }

 private:
  FastSlam<RangeBearingModel> pf_;
};

std::unique_ptr<ReplayFilter> make_replay_filter(const ReplayConfig& config, const std::vector<Pose2>& starts) {
  if (config.backend == "pf") return std::make_unique<PfReplay>(config, starts);
  return std::make_unique<EkfReplay>(config, starts);
}

}  // namespace

TrialInfo mrclam_trial_info(const MrclamDataset& data, const ReplayConfig& config) {
  validate_replay_config(config);
  const double t0 = mrclam_start_time(data);
  const Scenario scenario = parse_scenario(mrclam_scenario_yaml(data, t0), "<mrclam scenario>");
  TrialInfo info;
  info.scenario_name = scenario.name;
  info.scenario_hash = scenario.content_hash;
  info.scenario_content = scenario.content;
  info.planner = "replay";
  info.slam = config.backend;
  info.robots = static_cast<int>(data.robots.size());
  info.seed = config.backend == "pf" ? static_cast<std::uint64_t>(config.seed) : 0;
  info.config_json = config_to_json(stored_config(data, config)).dump();
  info.code_version = code_version();
  info.start_poses = scenario.starts;
  // the id covers the data and every replay setting, not only what the TrialConfig holds
  const std::string key = scenario.content_hash + "\n" + info.config_json + "\n" + replay_event_data(data, config).dump();
  info.trial_id = fmt::format("{:016x}", fnv1a64(key.data(), key.size()));
  return info;
}

ReplayResult replay_mrclam(const MrclamDataset& data, const ReplayConfig& config, TrialRecorder* recorder) {
  ReplayResult out;
  out.info = mrclam_trial_info(data, config);
  const int n = static_cast<int>(data.robots.size());
  const double t0 = mrclam_start_time(data);
  double data_end = t0;
  for (const auto& r : data.robots) {
    if (!r.odometry.empty()) data_end = std::max(data_end, r.odometry.back().time);
    if (!r.measurements.empty()) data_end = std::max(data_end, r.measurements.back().time);
  }
  const double t_end = config.duration > 0.0 ? std::min(data_end, t0 + config.duration) : data_end;
  out.start_time = t0;
  out.duration = t_end - t0;

  std::vector<Landmark> truth;
  for (const auto& l : data.landmarks)
    truth.push_back({l.subject - kMrclamFirstLandmarkSubject, {l.position.x(), l.position.y(), 0.0}});

  std::unique_ptr<ReplayFilter> filter = make_replay_filter(config, out.info.start_poses);

  std::vector<RobotRun> runs(n);
  for (int r = 0; r < n; ++r) {
    runs[r].time = t0;
    runs[r].dead_reckoning = out.info.start_poses[r];
  }
  const double outlier_gate = config.outlier_quantile < 1.0 ? chi2_quantile(config.outlier_quantile, 2) : INFINITY;
  const double nees_lo = chi2_quantile(0.025, 3), nees_hi = chi2_quantile(0.975, 3);
  const Eigen::Matrix3d ground_truth_covariance =
      Eigen::Vector3d(kGroundTruthStddev * kGroundTruthStddev, kGroundTruthStddev * kGroundTruthStddev,
                      kGroundTruthHeadingStddev * kGroundTruthHeadingStddev)
          .asDiagonal();

  // both estimates of robot r move on to time t under its current odometry sample
  auto advance = [&](int r, double t) {
    RobotRun& run = runs[r];
    const double dt = t - run.time;
    if (dt <= 0.0) return;
    // white noise on (v, w): a 1 s average has the configured standard deviation
    const double sv = config.v_stddev + config.v_stddev_per_v * std::abs(run.v);
    const double sw = config.w_stddev + config.w_stddev_per_w * std::abs(run.w);
    Eigen::Matrix2d q = Eigen::Vector2d(sv * sv / dt, sw * sw / dt).asDiagonal();
    filter->predict_velocity(r, run.v, run.w, dt, q);
    run.dead_reckoning = unicycle_step(run.dead_reckoning, run.v, run.w, dt);
    run.time = t;
  };

  TrialResult& result = out.result;
  TrialMetrics& m = result.metrics;
  SlamStepStats step_stats;
  double nis_sum = 0.0;
  long nis_dof = 0;
  std::set<int> seen;
  int step = 0;

  auto record = [&](double t) {
    for (int r = 0; r < n; ++r) advance(r, t);
    StepRecord rec;
    rec.team.step = step;
    rec.team.time = t - t0;
    rec.team.explored_fraction = kNoValue;
    rec.team.landmarks_mapped = filter->landmarks();
    rec.team.slam = step_stats;
    for (int r = 0; r < n; ++r) {
      RobotRun& run = runs[r];
      const auto& gt = data.robots[r].ground_truth;
      RobotStepRecord rr;
      // past the end of a robot's ground truth its last pose is held (robot 1 of dataset 6)
      rr.true_pose = interpolate_pose(gt, t);
      rr.estimated_pose = filter->pose(r);
      rr.pose_covariance = filter->pose_covariance(r);
      rr.command = {run.v, run.w};
      rr.observations = run.observations_this_step;
      rr.behaviour = "replay";
      if (covers(gt, t)) {
        const Eigen::Vector3d e(rr.estimated_pose.x - rr.true_pose.x, rr.estimated_pose.y - rr.true_pose.y,
                                wrap_angle(rr.estimated_pose.theta - rr.true_pose.theta));
        const double dx = run.dead_reckoning.x - rr.true_pose.x, dy = run.dead_reckoning.y - rr.true_pose.y;
        run.ate_sum_sq += e.head<2>().squaredNorm();
        run.dr_sum_sq += dx * dx + dy * dy;
        ++run.ate_samples;
        run.final_error = e.head<2>().norm();
        // NEES against the estimate's covariance plus the ground truth's own uncertainty: at
        // rest the filter's covariance is (near) singular and would judge millimetres of Vicon
        // jitter and clock offset as failures
        const Eigen::LLT<Eigen::Matrix3d> llt(rr.pose_covariance + ground_truth_covariance);
        if (llt.info() == Eigen::Success) {
          const double nees = e.dot(llt.solve(e));
          run.nees_sum += nees;
          ++run.nees_samples;
          run.nees_in_bounds += nees >= nees_lo && nees <= nees_hi;
        }
        if (run.has_last_true)
          run.path_length += std::hypot(rr.true_pose.x - run.last_true.x, rr.true_pose.y - run.last_true.y);
        run.last_true = rr.true_pose;
        run.has_last_true = true;
      }
      run.observations_this_step = 0;
      rec.robots.push_back(rr);
    }
    // the replay's own settings and the data's hash, which the stored TrialConfig cannot hold
    if (step == 0) rec.events.push_back(make_event(0, -1, "REPLAY", replay_event_data(data, config)));
    if (recorder) recorder->record_step(rec);
    step_stats = {};
    ++step;
  };

  if (recorder) recorder->begin(out.info);
  result.status = "finished";
  result.termination = "done";
  result.reason = t_end < data_end ? fmt::format("replayed the first {:.1f} s of {:.1f} s of data", t_end - t0, data_end - t0)
                                   : "end of the recorded data";
  try {
    record(t0);
    double next_record = t0 + config.record_period;
    const std::vector<MrclamEvent> events = merged_events(data);
    std::vector<RangeBearingObservation> batch;
    for (std::size_t k = 0; k < events.size();) {
      const MrclamEvent& e = events[k];
      if (e.time > t_end) break;
      const int r = e.robot;
      if (e.time < t0) {
        // before step 0 only the odometry sample in force matters
        if (e.kind == MrclamEventKind::kOdometry) {
          runs[r].v = data.robots[r].odometry[e.index].v;
          runs[r].w = data.robots[r].odometry[e.index].w;
        }
        ++k;
        continue;
      }
      // data at a recorded step's time counts in that step
      while (e.time > next_record) {
        record(next_record);
        next_record = t0 + config.record_period * step;
      }
      advance(r, e.time);
      if (e.kind == MrclamEventKind::kOdometry) {
        runs[r].v = data.robots[r].odometry[e.index].v;
        runs[r].w = data.robots[r].odometry[e.index].w;
        ++k;
        continue;
      }
      // one robot's sightings at one time stamp are one batch update
      batch.clear();
      for (; k < events.size() && events[k].time == e.time && events[k].robot == r &&
             events[k].kind == MrclamEventKind::kMeasurement;
           ++k) {
        const MrclamMeasurement& z = data.robots[r].measurements[events[k].index];
        RangeBearingObservation o;
        o.landmark_id = z.subject - kMrclamFirstLandmarkSubject;
        o.range = z.range;
        o.bearing = z.bearing;
        const double sr = config.range_stddev + config.range_stddev_per_m * z.range;
        o.covariance = Eigen::Vector2d(sr * sr, config.bearing_stddev * config.bearing_stddev).asDiagonal();
        batch.push_back(o);
        seen.insert(o.landmark_id);
      }
      runs[r].sightings += static_cast<int>(batch.size());
      runs[r].observations_this_step += static_cast<int>(batch.size());
      const int outliers = std::isfinite(outlier_gate) ? filter->drop_outliers(r, batch, outlier_gate) : 0;
      const SlamStepStats s = filter->update(r, batch);
      runs[r].sightings_used += s.matched + s.new_landmarks;
      step_stats.matched += s.matched;
      step_stats.new_landmarks += s.new_landmarks;
      step_stats.rejected += s.rejected + outliers;
      step_stats.nis += s.nis;
      step_stats.nis_dof += s.nis_dof;
      step_stats.true_matches += s.true_matches;
      step_stats.false_matches += s.false_matches;
      step_stats.missed_matches += s.missed_matches;
      step_stats.duplicates += s.duplicates;
      step_stats.capacity_rejected += s.capacity_rejected;
      add_association(m, s);
      nis_sum += s.nis;
      nis_dof += s.nis_dof;
      if (const std::string problem = filter->health_problem(); !problem.empty())
        throw TrialFailure(step, config.backend + ": " + problem);
    }
    while (next_record <= t_end + 1e-9) {
      record(next_record);
      next_record = t0 + config.record_period * step;
    }
  } catch (const TrialFailure& f) {
    result.status = "failed";
    result.termination = "error";
    result.reason = f.reason();
  }

  // the final map and the trial's figures
  std::vector<LandmarkEstimate> landmarks;
  filter->landmark_estimates(landmarks);
  const MapError map = landmark_map_error(landmarks, truth);
  m.exploration_time_s = out.duration;
  m.steps = step;
  m.explored_fraction = kNoValue;
  m.occupancy_accuracy = kNoValue;
  m.set_map_error(map);
  m.landmarks_mapped = map.mapped;
  m.landmarks_seen = static_cast<int>(seen.size());
  double ate = 0.0, dr = 0.0, nees = 0.0;
  long samples = 0, nees_samples = 0, in_bounds = 0;
  for (int r = 0; r < n; ++r) {
    const RobotRun& run = runs[r];
    ReplayRobotSummary s;
    if (run.ate_samples > 0) {
      s.ate_rms_m = std::sqrt(run.ate_sum_sq / static_cast<double>(run.ate_samples));
      s.dead_reckoning_ate_rms_m = std::sqrt(run.dr_sum_sq / static_cast<double>(run.ate_samples));
    }
    s.final_error_m = run.final_error;
    if (run.nees_samples > 0) {
      s.nees_mean = run.nees_sum / static_cast<double>(run.nees_samples);
      s.nees_in_bounds_fraction = static_cast<double>(run.nees_in_bounds) / static_cast<double>(run.nees_samples);
    }
    s.sightings = run.sightings;
    s.sightings_used = run.sightings_used;
    out.robots.push_back(s);
    ate += run.ate_sum_sq;
    dr += run.dr_sum_sq;
    samples += run.ate_samples;
    nees += run.nees_sum;
    nees_samples += run.nees_samples;
    in_bounds += run.nees_in_bounds;
    m.path_length_m.push_back(run.path_length);
    m.path_length_total_m += run.path_length;
    m.ate_rms_per_robot_m.push_back(s.ate_rms_m);
    m.dead_reckoning_ate_rms_per_robot_m.push_back(s.dead_reckoning_ate_rms_m);
    m.final_pose_error_m.push_back(s.final_error_m);
    m.nees_mean_per_robot.push_back(s.nees_mean);
  }
  if (samples > 0) {
    m.ate_rms_m = std::sqrt(ate / static_cast<double>(samples));
    m.dead_reckoning_ate_rms_m = std::sqrt(dr / static_cast<double>(samples));
  }
  if (nees_samples > 0) {
    m.nees_mean = nees / static_cast<double>(nees_samples);
    m.nees_in_bounds_fraction = static_cast<double>(in_bounds) / static_cast<double>(nees_samples);
  }
  if (nis_dof > 0) m.nis_mean = nis_sum / static_cast<double>(nis_dof);
  finish_association(m);
  if (recorder) {
    recorder->record_landmarks(landmarks);
    recorder->finish(result);
  }
  return out;
}

}  // namespace explora
