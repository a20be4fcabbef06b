// FastSLAM over a whole team (reference 4.3), written once against a measurement model
// (measurement_model.h) like the joint EKF. Each particle holds every robot's pose and its own
// map of small D x D landmark EKFs (particle_map.h, shared copy-on-write). Motion is kept per
// particle and robot as a pending Gaussian (mean and covariance, linearised per step) until the
// robot's next update draws the pose:
//  - FastSLAM 1.0 draws the pose from the motion alone, then weighs each observation by
//    N(nu; 0, H_m S_m H_m^T + R);
//  - FastSLAM 2.0 first refines the pending Gaussian by every matched observation in turn (an
//    EKF update of the pose against the particle's landmark) and draws from the result; the
//    weight of each observation is N(nu; 0, H_r S_x H_r^T + H_m S_m H_m^T + R) at the refined
//    pose so far (Montemerlo et al. 2003).
// Weights are kept in log space; low-variance resampling runs when the effective sample size
// drops below a fraction of the particle count. The team estimate comes from the cloud.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "explora/geometry.h"
#include "explora/rng.h"
#include "explora/robot.h"
#include "explora/slam.h"
#include "slam/covariance_check.h"
#include "slam/data_association.h"
#include "slam/measurement_model.h"
#include "slam/particle_map.h"
#include "slam/resampling.h"

namespace explora {

enum class PfProposal { kFastSlam1, kFastSlam2 };
enum class PfAssociation { kKnown, kMaximumLikelihood };
enum class PfEstimate { kMean, kBest };

struct FastSlamOptions {
  int particles = 100;
  PfProposal proposal = PfProposal::kFastSlam2;
  double resample_threshold = 0.5;  // resample when ESS < this * particles
  PfAssociation association = PfAssociation::kMaximumLikelihood;
  double gate_quantile = 0.99;            // matching gate on the squared Mahalanobis distance
  double new_landmark_quantile = 0.9999;  // farther than this from every landmark: a new one
  PfEstimate estimate = PfEstimate::kMean;
  double proposal_inflation = 1.0;  // factor on the motion noise covariance the proposal draws from
  double roughening = 0.0;          // jitter after resampling, in standard deviations of the cloud
};

/// A draw from N(mean, covariance) for a positive semi-definite 3 x 3 covariance (a Cholesky
/// factor that zeroes the directions without variance); the heading is wrapped. Always draws
/// three normals, so the stream does not depend on the covariance.
inline Eigen::Vector3d sample_pose_gaussian(const Eigen::Vector3d& mean, const Eigen::Matrix3d& c, Rng& rng) {
  Eigen::Matrix3d l = Eigen::Matrix3d::Zero();
  const double tiny = 1e-14 * (c.trace() + 1e-300);
  for (int j = 0; j < 3; ++j) {
    double d = c(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (d <= tiny) continue;  // a direction without variance (or rounding below it)
    l(j, j) = std::sqrt(d);
    for (int i = j + 1; i < 3; ++i) {
      double s = c(i, j);
      for (int k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
      l(i, j) = s / l(j, j);
    }
  }
  const Eigen::Vector3d z(rng.normal(), rng.normal(), rng.normal());
  Eigen::Vector3d x = mean + l * z;
  x.z() = wrap_angle(x.z());
  return x;
}

template <class Model> class FastSlam {
 public:
  static constexpr int kK = Model::kMeasurement;
  static constexpr int kD = Model::kLandmark;
  using Observation = typename Model::Observation;
  using Map = ParticleMap<kD>;
  using LandmarkVector = Eigen::Matrix<double, kD, 1>;
  using LandmarkCovariance = Eigen::Matrix<double, kD, kD>;

  FastSlam(FastSlamOptions options, std::uint64_t seed, Model model = {})
      : options_(options), model_(std::move(model)), rng_(seed) {}

  /// Every particle at the known start poses with no pose uncertainty (this fixes the global
  /// frame), empty maps, uniform weights.
  void initialize(const std::vector<Pose2>& start_poses);

  int particles() const { return options_.particles; }
  int robots() const { return robots_; }
  const FastSlamOptions& options() const { return options_; }

  /// Prediction from an odometry increment with the rot1-trans-rot2 noise model (reference 1.3).
  void predict(int robot, const OdometryIncrement& inc, const OdometryConfig& noise);
  /// Prediction by unicycle motion (v, w) over dt, with the covariance of (v, w).
  void predict_velocity(int robot, double v, double w, double dt, const Eigen::Matrix2d& vw_covariance);
  /// Draws the robot's pose in every particle (through its observations under FastSLAM 2.0),
  /// associates and weighs them, updates the landmarks and adds new ones. Returns the figures of
  /// the particle with the highest weight afterwards.
  SlamStepStats update(int robot, const std::vector<Observation>& observations);
  /// update() without observations: draws the pending motion of the robot in every particle.
  void draw_pending(int robot) { update(robot, {}); }
  /// Low-variance resampling when ESS < resample_threshold * particles; true when it resampled.
  bool resample_if_needed();

  const std::vector<double>& weights() const { return weights_; }
  double effective_sample_size() const { return explora::effective_sample_size(weights_); }
  int resamplings() const { return resamplings_; }
  /// The parent of each particle in the last resampling.
  const std::vector<int>& last_parents() const { return parents_; }
  /// The particle with the highest cumulative log likelihood along its ancestry.
  int best_particle() const;
  /// Particle p's pose of robot r (the pending mean until the next draw).
  Pose2 particle_pose(int p, int r) const {
    const Eigen::Vector3d& x = pose_[index(p, r)];
    return {x.x(), x.y(), x.z()};
  }
  const Eigen::Matrix3d& pending_covariance(int p, int r) const { return pending_[index(p, r)]; }
  const Map& map(int p) const { return maps_[p]; }

  /// The estimate of robot r: the weighted mean (heading by circular mean) or the best particle.
  Pose2 pose(int robot) const;
  /// E[(x - x_hat)(x - x_hat)^T] over the cloud (a Gaussian mixture: the particles and their
  /// pending motion) about the estimate x_hat of pose(); the heading difference wrapped.
  Eigen::Matrix3d pose_covariance(int robot) const;
  /// The map estimate as 3D points: with known association every particle holds the same
  /// landmarks in the same order and the mean estimate averages them (mean and covariance of
  /// the mixture); otherwise the maps do not correspond and the best particle's map is used.
  void landmark_estimates(std::vector<LandmarkEstimate>& out) const;
  /// Landmark i of the estimate in the model's own coordinates (mean, covariance).
  void landmark(int i, LandmarkVector& mean, LandmarkCovariance& covariance) const;
  int landmarks() const;
  /// With known association: the index of the landmark of this true id in every map, or -1.
  int known_index(int true_id) const {
    const auto it = by_true_id_.find(true_id);
    return it == by_true_id_.end() ? -1 : it->second;
  }

  /// Empty while the filter is healthy, else what went wrong.
  std::string health_problem() const { return problem_; }
  /// Bytes held: per-particle arrays, map block tables and every distinct map block once.
  std::size_t memory_bytes() const;

 private:
  struct Pairing {
    int observation;
    int landmark;
  };
  int index(int p, int r) const { return p * robots_ + r; }
  void update_particle(int p, int robot, const std::vector<Observation>& obs, SlamStepStats& stats);
  // the landmark of map m that best explains observation i (the largest likelihood inside the
  // gate, not one already used in this update) or -1; min_d2 gets the least distance seen
  int match_ml(const Map& m, const Eigen::Vector3d& x, const Eigen::Matrix3d& sx, int i, double& min_d2) const;
  Eigen::Vector3d centre(int robot) const;

  FastSlamOptions options_;
  Model model_;
  Rng rng_;
  int robots_ = 0;
  std::vector<Eigen::Vector3d> pose_;     // particles x robots: the pose (or pending mean)
  std::vector<Eigen::Matrix3d> pending_;  // particles x robots: pending motion covariance
  std::vector<Map> maps_;
  std::vector<double> log_w_, weights_, score_;
  std::vector<SlamStepStats> stats_;
  int resamplings_ = 0;
  std::string problem_;
  // known association: every particle has the same landmarks in the same order
  std::unordered_map<int, int> by_true_id_;
  int known_landmarks_ = 0;
  // scratch, kept to avoid allocating per update
  std::vector<typename Model::Measurement> z_;
  std::vector<typename Model::MeasurementCovariance> r_;
  std::vector<double> log_p0_;
  std::vector<int> known_match_;
  std::vector<char> known_new_;
  std::vector<Pairing> pairs_;
  std::vector<int> new_obs_;
  std::vector<int> parents_;
  std::vector<Eigen::Vector3d> pose_next_;
  std::vector<Eigen::Matrix3d> pending_next_;
  std::vector<Map> maps_next_;
  std::vector<double> score_next_;
  double gate_ = 0.0, new_gate_ = 0.0;

  void roughen();
};

// ---------------------------------------------------------------------------------------------

template <class Model> void FastSlam<Model>::initialize(const std::vector<Pose2>& start_poses) {
  assert(options_.particles > 0);
  const int m = options_.particles;
  robots_ = static_cast<int>(start_poses.size());
  pose_.resize(static_cast<std::size_t>(m) * robots_);
  pending_.assign(pose_.size(), Eigen::Matrix3d::Zero());
  for (int p = 0; p < m; ++p)
    for (int r = 0; r < robots_; ++r) pose_[index(p, r)] = {start_poses[r].x, start_poses[r].y, start_poses[r].theta};
  maps_.assign(m, Map());
  maps_next_.assign(m, Map());
  log_w_.assign(m, 0.0);
  weights_.assign(m, 1.0 / m);
  score_.assign(m, 0.0);
  stats_.assign(m, SlamStepStats{});
  by_true_id_.clear();
  known_landmarks_ = 0;
  resamplings_ = 0;
  problem_.clear();
  gate_ = chi2_quantile(options_.gate_quantile, kK);
  new_gate_ = chi2_quantile(options_.new_landmark_quantile, kK);
}

template <class Model>
void FastSlam<Model>::predict(int robot, const OdometryIncrement& inc, const OdometryConfig& noise) {
  const Eigen::Vector3d sd = odometry_noise_stddev(inc, noise);
  const Eigen::Vector3d var = sd.cwiseAbs2();
  const double t = inc.trans;
  for (int p = 0; p < options_.particles; ++p) {
    Eigen::Vector3d& x = pose_[index(p, robot)];
    Eigen::Matrix3d& s = pending_[index(p, robot)];
    const double h = x.z() + inc.rot1, c = std::cos(h), sn = std::sin(h);
    Eigen::Matrix3d f;
    f << 1.0, 0.0, -t * sn, 0.0, 1.0, t * c, 0.0, 0.0, 1.0;
    // d(pose)/d(rot1, trans, rot2)
    Eigen::Matrix3d g;
    g << -t * sn, c, 0.0, t * c, sn, 0.0, 1.0, 0.0, 1.0;
    const Eigen::Matrix3d q = options_.proposal_inflation * (g * var.asDiagonal() * g.transpose());
    s = f * s * f.transpose() + q;
    x << x.x() + t * c, x.y() + t * sn, wrap_angle(x.z() + inc.rot1 + inc.rot2);
  }
}

template <class Model>
void FastSlam<Model>::predict_velocity(int robot, double v, double w, double dt, const Eigen::Matrix2d& vw_covariance) {
  for (int p = 0; p < options_.particles; ++p) {
    Eigen::Vector3d& x = pose_[index(p, robot)];
    Eigen::Matrix3d& s = pending_[index(p, robot)];
    const double mid = x.z() + 0.5 * w * dt, c = std::cos(mid), sn = std::sin(mid);
    Eigen::Matrix3d f;
    f << 1.0, 0.0, -v * dt * sn, 0.0, 1.0, v * dt * c, 0.0, 0.0, 1.0;
    Eigen::Matrix<double, 3, 2> g;
    g << dt * c, -0.5 * v * dt * dt * sn, dt * sn, 0.5 * v * dt * dt * c, 0.0, dt;
    s = f * s * f.transpose() + options_.proposal_inflation * (g * vw_covariance * g.transpose());
    const Pose2 next = unicycle_step({x.x(), x.y(), x.z()}, v, w, dt);
    x << next.x, next.y, next.theta;
  }
}

template <class Model>
int FastSlam<Model>::match_ml(const Map& m, const Eigen::Vector3d& x, const Eigen::Matrix3d& sx, int i,
                              double& min_d2) const {
  min_d2 = std::numeric_limits<double>::infinity();
  if (m.size() == 0) return -1;
  // first-order world-frame spread of the observed point; candidates more than sqrt(2) times the
  // larger gate's distance away (in that metric) are skipped without the exact distance
  const auto inv = model_.inverse(x, z_[i]);
  const double spread = (inv.j_r * sx * inv.j_r.transpose()).trace() + (inv.j_z * r_[i] * inv.j_z.transpose()).trace();
  const double bound = 2.0 * std::max(gate_, new_gate_);
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int b = 0; b < m.blocks(); ++b) {
    const typename Map::Block& blk = m.block(b);
    const LandmarkVector gap = (blk.lo - inv.m).cwiseMax(inv.m - blk.hi).cwiseMax(0.0);
    if (gap.squaredNorm() > bound * (spread + blk.max_trace)) continue;
    for (int k = 0; k < blk.size; ++k) {
      const MapLandmark<kD>& l = blk.items[k];
      if ((l.mean - inv.m).squaredNorm() > bound * (spread + l.covariance.trace())) continue;
      const int j = b * Map::kBlock + k;
      bool used = false;
      for (const Pairing& pr : pairs_) used = used || pr.landmark == j;
      const auto pred = model_.predict(x, l.mean);
      if (!pred.valid) continue;
      const Eigen::Matrix<double, kK, kK> s =
          pred.h_r * sx * pred.h_r.transpose() + pred.h_m * l.covariance * pred.h_m.transpose() + r_[i];
      const Eigen::LLT<Eigen::Matrix<double, kK, kK>> llt(s);
      const auto nu = model_.innovation(z_[i], pred.h);
      const double d2 = nu.dot(llt.solve(nu));
      min_d2 = std::min(min_d2, d2);
      if (used || d2 >= gate_) continue;
      // maximum likelihood: the smallest d2 + log det S
      double log_det = 0.0;
      for (int a = 0; a < kK; ++a) log_det += 2.0 * std::log(llt.matrixL()(a, a));
      if (d2 + log_det < best_cost) {
        best_cost = d2 + log_det;
        best = j;
      }
    }
  }
  return best;
}

template <class Model>
void FastSlam<Model>::update_particle(int p, int robot, const std::vector<Observation>& obs, SlamStepStats& stats) {
  constexpr double kLog2Pi = 1.8378770664093453;
  const int q = static_cast<int>(obs.size());
  Map& map = maps_[p];
  Eigen::Vector3d x = pose_[index(p, robot)];
  Eigen::Matrix3d sx = pending_[index(p, robot)];
  if (options_.proposal == PfProposal::kFastSlam1) {
    x = sample_pose_gaussian(x, sx, rng_);
    sx.setZero();
  }
  const bool refine = options_.proposal == PfProposal::kFastSlam2;
  double lw = 0.0;
  pairs_.clear();
  new_obs_.clear();
  for (int i = 0; i < q; ++i) {
    int j = -1;
    bool is_new = false;
    if (options_.association == PfAssociation::kKnown) {
      j = known_match_[i];
      is_new = known_new_[i];
    } else {
      double min_d2 = 0.0;
      j = match_ml(map, x, sx, i, min_d2);
      is_new = j < 0 && min_d2 > new_gate_;
    }
    // a landmark behind the camera (pixel space) cannot explain the observation
    if constexpr (!Model::kAlwaysPredictable)
      if (j >= 0 && !model_.predict(x, map[j].mean).valid) j = -1;
    if (j < 0) {
      // an unexplained observation has the density at the new-landmark gate
      lw += log_p0_[i];
      if (is_new)
        new_obs_.push_back(i);
      else
        ++stats.rejected;
      continue;
    }
    const MapLandmark<kD>& l = map[j];
    const auto pred = model_.predict(x, l.mean);
    const Eigen::Matrix<double, kK, kK> s =
        pred.h_r * sx * pred.h_r.transpose() + pred.h_m * l.covariance * pred.h_m.transpose() + r_[i];
    const Eigen::LLT<Eigen::Matrix<double, kK, kK>> llt(s);
    const Eigen::Matrix<double, kK, 1> nu = model_.innovation(z_[i], pred.h);
    const double d2 = nu.dot(llt.solve(nu));
    double log_det = 0.0;
    for (int a = 0; a < kK; ++a) log_det += 2.0 * std::log(llt.matrixL()(a, a));
    lw += -0.5 * (d2 + log_det + kK * kLog2Pi);
    stats.nis += d2;
    stats.nis_dof += kK;
    ++stats.matched;
    if (refine) {
      // the pose proposal absorbs this observation: K = S_x H_r^T S^-1
      const Eigen::Matrix<double, 3, kK> k = llt.solve(pred.h_r * sx).transpose();
      x += k * nu;
      x.z() = wrap_angle(x.z());
      sx -= k * s * k.transpose();
      sx = (0.5 * (sx + sx.transpose())).eval();  // evaluated first: in place it would alias
    }
    pairs_.push_back({i, j});
  }
  if (refine) x = sample_pose_gaussian(x, sx, rng_);
  // the landmark EKFs, at the drawn pose
  for (const Pairing& pr : pairs_) {
    const MapLandmark<kD>& l = map[pr.landmark];
    const auto pred = model_.predict(x, l.mean);
    const Eigen::Matrix<double, kD, kK> b = l.covariance * pred.h_m.transpose();
    const Eigen::Matrix<double, kK, kK> s = pred.h_m * b + r_[pr.observation];
    const Eigen::LLT<Eigen::Matrix<double, kK, kK>> llt(s);
    const Eigen::Matrix<double, kD, kK> k = llt.solve(b.transpose()).transpose();
    const LandmarkVector mean = l.mean + k * model_.innovation(z_[pr.observation], pred.h);
    const LandmarkCovariance updated = l.covariance - k * b.transpose();
    const LandmarkCovariance cov = 0.5 * (updated + updated.transpose());  // not in place: that would alias
    if (problem_.empty())
      if (const std::string bad = covariance_problem(cov); !bad.empty())
        problem_ = "covariance of landmark " + std::to_string(pr.landmark) + " in particle " + std::to_string(p) + " " + bad;
    map.set(pr.landmark, mean, cov);
  }
  for (int i : new_obs_) {
    const auto inv = model_.inverse(x, z_[i]);
    MapLandmark<kD> l;
    l.mean = inv.m;
    const LandmarkCovariance c = inv.j_z * r_[i] * inv.j_z.transpose();
    l.covariance = 0.5 * (c + c.transpose());
    l.true_id = Model::landmark_id(obs[i]);
    map.push_back(l);
    ++stats.new_landmarks;
  }
  pose_[index(p, robot)] = x;
  pending_[index(p, robot)].setZero();
  log_w_[p] += lw;
  score_[p] += lw;
}

template <class Model>
SlamStepStats FastSlam<Model>::update(int robot, const std::vector<Observation>& obs) {
  const int q = static_cast<int>(obs.size());
  z_.resize(q);
  r_.resize(q);
  log_p0_.resize(q);
  for (int i = 0; i < q; ++i) {
    z_[i] = model_.measurement(obs[i]);
    r_[i] = model_.covariance(obs[i]);
    const Eigen::LLT<typename Model::MeasurementCovariance> llt(r_[i]);
    double log_det = 0.0;
    for (int a = 0; a < kK; ++a) log_det += 2.0 * std::log(llt.matrixL()(a, a));
    log_p0_[i] = -0.5 * (new_gate_ + log_det + kK * 1.8378770664093453);
  }
  if (options_.association == PfAssociation::kKnown) {
    // the same for every particle: a known id matches, an unknown one starts a landmark (the
    // same new id twice in one update: the second is left out)
    known_match_.assign(q, -1);
    known_new_.assign(q, 0);
    for (int i = 0; i < q; ++i) {
      const int id = Model::landmark_id(obs[i]);
      bool earlier = false;
      for (int e = 0; e < i; ++e) earlier = earlier || Model::landmark_id(obs[e]) == id;
      if (earlier) continue;
      const auto it = by_true_id_.find(id);
      if (it != by_true_id_.end())
        known_match_[i] = it->second;
      else
        known_new_[i] = 1;
    }
  }
  for (int p = 0; p < options_.particles; ++p) {
    stats_[p] = {};
    update_particle(p, robot, obs, stats_[p]);
  }
  if (options_.association == PfAssociation::kKnown)
    for (int i = 0; i < q; ++i)
      if (known_new_[i]) by_true_id_.emplace(Model::landmark_id(obs[i]), known_landmarks_++);
  if (!normalize_log_weights(log_w_, weights_)) {
    problem_ = "no particle has a finite weight";
    return {};
  }
  for (int p = 0; p < options_.particles; ++p) {
    if (!std::isfinite(weights_[p])) problem_ = "non-finite weight of particle " + std::to_string(p);
    if (!pose_[index(p, robot)].allFinite()) problem_ = "non-finite pose in particle " + std::to_string(p);
  }
  int top = 0;
  for (int p = 1; p < options_.particles; ++p)
    if (weights_[p] > weights_[top]) top = p;
  return stats_[top];
}

template <class Model> bool FastSlam<Model>::resample_if_needed() {
  const int m = options_.particles;
  if (!problem_.empty() || effective_sample_size() >= options_.resample_threshold * m) return false;
  low_variance_resample(weights_, rng_, parents_);
  pose_next_.resize(pose_.size());
  pending_next_.resize(pending_.size());
  score_next_.resize(m);
  for (int k = 0; k < m; ++k) {
    const int a = parents_[k];
    for (int r = 0; r < robots_; ++r) {
      pose_next_[index(k, r)] = pose_[index(a, r)];
      pending_next_[index(k, r)] = pending_[index(a, r)];
    }
    maps_next_[k] = maps_[a];  // block pointers only; reuses the table's capacity
    score_next_[k] = score_[a];
  }
  pose_.swap(pose_next_);
  pending_.swap(pending_next_);
  maps_.swap(maps_next_);
  score_.swap(score_next_);
  // the old tables would keep every block shared and force needless clones
  for (Map& old : maps_next_) old.clear();
  std::fill(log_w_.begin(), log_w_.end(), 0.0);
  std::fill(weights_.begin(), weights_.end(), 1.0 / m);
  if (options_.roughening > 0.0) roughen();
  ++resamplings_;
  return true;
}

template <class Model> void FastSlam<Model>::roughen() {
  // resampling copies poses, so the cloud loses spread; a jitter of a fraction of each axis'
  // spread (Gordon, Salmond and Smith 1993) gives some back
  const int m = options_.particles;
  for (int r = 0; r < robots_; ++r) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    const Eigen::Vector3d ref = pose_[index(0, r)];
    for (int p = 0; p < m; ++p) {
      Eigen::Vector3d d = pose_[index(p, r)] - ref;
      d.z() = wrap_angle(d.z());
      mean += d / m;
    }
    Eigen::Vector3d var = Eigen::Vector3d::Zero();
    for (int p = 0; p < m; ++p) {
      Eigen::Vector3d d = pose_[index(p, r)] - ref - mean;
      d.z() = wrap_angle(d.z());
      var += d.cwiseAbs2() / m;
    }
    const Eigen::Vector3d sd = options_.roughening * var.cwiseSqrt();
    for (int p = 0; p < m; ++p) {
      Eigen::Vector3d& x = pose_[index(p, r)];
      x += Eigen::Vector3d(sd.x() * rng_.normal(), sd.y() * rng_.normal(), sd.z() * rng_.normal());
      x.z() = wrap_angle(x.z());
    }
  }
}

template <class Model> int FastSlam<Model>::best_particle() const {
  int top = 0;
  for (int p = 1; p < options_.particles; ++p)
    if (score_[p] > score_[top]) top = p;
  return top;
}

template <class Model> Eigen::Vector3d FastSlam<Model>::centre(int robot) const {
  if (options_.estimate == PfEstimate::kBest) return pose_[index(best_particle(), robot)];
  double x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  for (int p = 0; p < options_.particles; ++p) {
    const Eigen::Vector3d& v = pose_[index(p, robot)];
    const double w = weights_[p];
    x += w * v.x();
    y += w * v.y();
    c += w * std::cos(v.z());
    s += w * std::sin(v.z());
  }
  return {x, y, std::atan2(s, c)};
}

template <class Model> Pose2 FastSlam<Model>::pose(int robot) const {
  const Eigen::Vector3d v = centre(robot);
  return {v.x(), v.y(), v.z()};
}

template <class Model> Eigen::Matrix3d FastSlam<Model>::pose_covariance(int robot) const {
  const Eigen::Vector3d mid = centre(robot);
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (int p = 0; p < options_.particles; ++p) {
    Eigen::Vector3d d = pose_[index(p, robot)] - mid;
    d.z() = wrap_angle(d.z());
    c.noalias() += weights_[p] * (d * d.transpose() + pending_[index(p, robot)]);
  }
  return 0.5 * (c + c.transpose());
}

template <class Model> int FastSlam<Model>::landmarks() const {
  if (options_.association == PfAssociation::kKnown) return known_landmarks_;
  return maps_[best_particle()].size();
}

template <class Model>
void FastSlam<Model>::landmark(int i, LandmarkVector& mean, LandmarkCovariance& covariance) const {
  if (options_.association != PfAssociation::kKnown || options_.estimate == PfEstimate::kBest) {
    const MapLandmark<kD>& l = maps_[best_particle()][i];
    mean = l.mean;
    covariance = l.covariance;
    return;
  }
  mean.setZero();
  for (int p = 0; p < options_.particles; ++p) mean += weights_[p] * maps_[p][i].mean;
  covariance.setZero();
  for (int p = 0; p < options_.particles; ++p) {
    const MapLandmark<kD>& l = maps_[p][i];
    const LandmarkVector d = l.mean - mean;
    covariance.noalias() += weights_[p] * (l.covariance + d * d.transpose());
  }
}

template <class Model> void FastSlam<Model>::landmark_estimates(std::vector<LandmarkEstimate>& out) const {
  const int n = landmarks();
  const Map& best = maps_[best_particle()];
  out.resize(n);
  LandmarkVector mean;
  LandmarkCovariance cov;
  for (int i = 0; i < n; ++i) {
    landmark(i, mean, cov);
    out[i] = {i, best[i].true_id, Model::to_point(mean), Model::to_point_covariance(cov)};
  }
}

template <class Model> std::size_t FastSlam<Model>::memory_bytes() const {
  std::size_t bytes = pose_.capacity() * sizeof(Eigen::Vector3d) + pending_.capacity() * sizeof(Eigen::Matrix3d) +
                      (log_w_.capacity() + weights_.capacity() + score_.capacity()) * sizeof(double) +
                      stats_.capacity() * sizeof(SlamStepStats);
  std::unordered_set<const void*> blocks;
  for (const Map& m : maps_) {
    bytes += m.own_bytes();
    for (int b = 0; b < m.blocks(); ++b) blocks.insert(m.block_identity(b));
  }
  return bytes + blocks.size() * sizeof(typename Map::Block);
}

// Both models are instantiated once, in particle_filter.cpp (see joint_ekf.h).
extern template class FastSlam<StereoModel>;
extern template class FastSlam<RangeBearingModel>;

}  // namespace explora
