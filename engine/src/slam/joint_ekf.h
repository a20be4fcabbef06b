// One joint EKF over the poses of every robot of a team (3 each) and one shared landmark map
// (reference 4.2), written once against a measurement model (measurement_model.h). State layout:
// [x_r0, ..., x_r(N-1), m_0, ..., m_(M-1)]. Costs: a prediction touches only its robot's rows and
// columns (O(n)); an update of one robot's q matched observations is one batch: B = P H^T is formed
// from the robot and landmark columns only (H is never dense), and P changes by one symmetric
// rank-2kq pass over its lower triangle. Only the lower triangle of P is kept: the accessors below
// read it as the symmetric matrix (mirroring the whole matrix after every update was 15-19 % of a
// whole 5-robot trial).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "explora/geometry.h"
#include "explora/robot.h"
#include "slam/covariance_check.h"
#include "slam/data_association.h"
#include "slam/measurement_model.h"

namespace explora {

enum class Association { kKnown, kNearestNeighbour, kJcbb, kAppearance };
enum class NearestBy { kDescriptor, kMahalanobis };

// The filter's own defaults are the textbook EKF; EkfConfig (explora/slam/ekf.h) holds the trial defaults.
struct JointEkfOptions {
  Association association = Association::kNearestNeighbour;
  double gate_quantile = 0.99;            // individual (and joint) compatibility gate
  double new_landmark_quantile = 0.9999;  // farther than this from every landmark: a new one
  int confirm_after = 1;                  // sightings before a landmark counts as confirmed
  int max_landmarks = 1000;               // state capacity; later new landmarks are rejected
  bool joseph = true;                     // Joseph-form covariance update
  // first-estimate Jacobians (Huang, Mourikis and Roumeliotis 2008): each landmark's Jacobians at
  // its first estimate and each robot's at its propagated pose, so that the filter gains no
  // information along the unobservable directions (global position and heading)
  bool first_estimate_jacobians = false;
  // observability-constrained measurement Jacobians (Huang, Mourikis and Roumeliotis 2010): those
  // of the current estimate, moved to the nearest (Frobenius) that annihilates the unobservable
  // directions of the first estimates; the motion and augmentation Jacobians stay the first
  // estimates' (needs first_estimate_jacobians)
  bool observability_constrained = false;
  // Gauss-Newton iterations of each batch update (the iterated EKF, Bell and Cathey 1993): h and
  // the projection's Jacobian re-evaluated at the posterior, so that a wide prior (a loop closure)
  // is not linearised at a mean far from the truth; 1 = the plain EKF
  int update_iterations = 1;
  // the recursive update filter (Zanetti 2012): each batch update applied in this many fractions
  // (gain factor 1 / (N - i + 1) at fraction i), h and the projection's Jacobian re-evaluated before
  // each (the robot-frame Jacobians stay FEJ's when those are on); a linear model gets the plain
  // update, a wide prior moves in relinearised steps
  int update_steps = 1;
  // ... only when the updating robot's prior heading standard deviation exceeds this (rad; 0 =
  // always): small updates are near-linear, the wide priors of loop closures are not
  double recursive_heading_sd = 0.0;
  double descriptor_threshold = 0.5;      // appearance: descriptor distance below which a landmark may match
  NearestBy nearest_by = NearestBy::kDescriptor;  // appearance: among the candidates, the nearest by this
  // observations measured deeper than this start no landmark: a single far stereo point is too
  // skewed for a Gaussian (its linearised covariance is smallest where its depth came out too near)
  double max_new_depth = std::numeric_limits<double>::infinity();
  // a new landmark's mean and the measurement's share of its covariance from the unscented
  // transform of the inverse model over the measurement noise (2k sigma points, the robot at its
  // estimate), instead of the linearisation at the noisy measurement: the stereo depth f b / d is
  // convex in the disparity, and its linearised variance is smallest where the disparity came out
  // too large, so a new landmark's depth error over its deviation is biased toward the robot
  bool unscented_landmark_init = false;
};

/// Association outcomes and consistency of one update (or a sum of them).
struct EkfUpdateStats {
  int matched = 0;
  int new_landmarks = 0;
  int rejected = 0;  // not used: between the gates, a duplicate pairing, or the map was full
  double nis = 0.0;
  int nis_dof = 0;
  // against the ids the observations carry (the simulator's truth; never used to associate
  // unless the association is `known`)
  int true_matches = 0;       // matched to a landmark created from the same true landmark
  int false_matches = 0;      // matched to a landmark of another true landmark
  int missed_matches = 0;     // not matched although the state holds its true landmark
  int duplicates = 0;         // of those, started a second landmark of the same true landmark
  int capacity_rejected = 0;  // new landmarks refused because the state held max_landmarks

  EkfUpdateStats& operator+=(const EkfUpdateStats& o) {
    matched += o.matched;
    new_landmarks += o.new_landmarks;
    rejected += o.rejected;
    true_matches += o.true_matches;
    false_matches += o.false_matches;
    missed_matches += o.missed_matches;
    duplicates += o.duplicates;
    capacity_rejected += o.capacity_rejected;
    nis += o.nis;
    nis_dof += o.nis_dof;
    return *this;
  }
};

template <class Model> class JointEkf {
 public:
  static constexpr int kK = Model::kMeasurement;
  static constexpr int kD = Model::kLandmark;
  using Observation = typename Model::Observation;
  using LandmarkVector = typename Model::LandmarkVector;
  using LandmarkCovariance = Eigen::Matrix<double, kD, kD>;

  explicit JointEkf(JointEkfOptions options = {}, Model model = {}) : options_(options), model_(std::move(model)) {}

  /// Known start poses with zero covariance (this fixes the global frame); no landmarks.
  void initialize(const std::vector<Pose2>& start_poses);

  int robots() const { return robots_; }
  int landmarks() const { return static_cast<int>(landmarks_.size()); }
  int state_size() const { return n_; }
  const JointEkfOptions& options() const { return options_; }
  const Model& model() const { return model_; }

  Pose2 pose(int robot) const { return {x_[3 * robot], x_[3 * robot + 1], x_[3 * robot + 2]}; }
  Eigen::Matrix3d pose_covariance(int robot) const { return symmetric_block<3, 3>(3 * robot, 3 * robot); }
  LandmarkVector landmark(int i) const { return x_.template segment<kD>(landmark_row(i)); }
  LandmarkCovariance landmark_covariance(int i) const {
    return symmetric_block<kD, kD>(landmark_row(i), landmark_row(i));
  }
  int landmark_true_id(int i) const { return landmarks_[i].true_id; }
  int landmark_sightings(int i) const { return landmarks_[i].sightings; }
  bool landmark_confirmed(int i) const { return landmarks_[i].sightings >= options_.confirm_after; }
  /// The state mean (a view of the used part) and covariance (a full symmetric copy, O(n^2)).
  auto mean() const { return x_.head(n_); }
  Eigen::MatrixXd covariance() const { return P_.topLeftCorner(n_, n_).template selfadjointView<Eigen::Lower>(); }

  /// Prediction from an odometry increment with the rot1-trans-rot2 noise model (reference 1.3).
  void predict(int robot, const OdometryIncrement& inc, const OdometryConfig& noise);
  /// Prediction by unicycle motion (v, w) over dt, with the covariance of (v, w).
  void predict_velocity(int robot, double v, double w, double dt, const Eigen::Matrix2d& vw_covariance);
  /// General prediction: new mean, its Jacobian F w.r.t. the old pose, additive noise Q (pose space).
  void predict(int robot, const Pose2& new_pose, const Eigen::Matrix3d& f, const Eigen::Matrix3d& q);

  /// Associates one robot's observations, updates with the matched ones in one batch, then adds
  /// the new landmarks from the updated pose.
  EkfUpdateStats update(int robot, const std::vector<Observation>& observations);
  /// The landmarks (indices) the last update() matched or started, in observation order.
  const std::vector<int>& last_update_landmarks() const { return last_update_landmarks_; }

  /// Per observation: its landmark index or -1, and whether an unmatched one would start a landmark.
  struct AssociationResult {
    std::vector<int> match;
    std::vector<char> is_new;
  };
  /// The association update() would use, without changing the filter.
  AssociationResult associate(int robot, const std::vector<Observation>& observations) const;

  /// Empty while the filter is healthy, else what went wrong (NaN, negative variance).
  std::string health_problem() const;

 private:
  struct LandmarkInfo {
    int true_id = -1;
    int sightings = 0;
    LandmarkVector first;  // the estimate it was added with (first-estimate Jacobians)
    Descriptor descriptor;  // the mean of the descriptors it was seen with
    int descriptor_samples = 0;
  };
  struct Pairing {
    int observation;
    int landmark;
  };

  int landmark_row(int i) const { return 3 * robots_ + kD * i; }
  void reserve(int n);
  Eigen::Vector3d pose_vector(int robot) const { return x_.template segment<3>(3 * robot); }
  // the prediction of landmark j from the robot's current pose, with Jacobians at the
  // linearisation point the options choose
  typename Model::Prediction predict_landmark(int robot, const Eigen::Vector3d& xr, int j) const {
    return predict_landmark_at(robot, xr, landmark(j), j);
  }
  // the same with landmark j at m (an iterate of the update)
  typename Model::Prediction predict_landmark_at(int robot, const Eigen::Vector3d& xr, const LandmarkVector& m,
                                                 int j) const {
    if (options_.observability_constrained)
      return observability_constrained(model_.predict(xr, m), propagated_[robot], landmarks_[j].first);
    if (options_.first_estimate_jacobians)
      return model_.predict_linearised(xr, m, propagated_[robot], landmarks_[j].first);
    return model_.predict(xr, m);
  }
  // squared Mahalanobis distance of observation i against landmark j, or +inf when it cannot pass
  // `bound` (a cheap trace bound skips most far landmarks)
  void individual_distances(int robot, const std::vector<Observation>& obs, double bound, Eigen::MatrixXd& d2) const;
  double joint_distance(int robot, const std::vector<Observation>& obs, const std::vector<int>& hypothesis) const;
  // nu and S of the pairs at the current estimate; with b also B = P H^T, and then with preds_out
  // the pairs' predictions (their Jacobians)
  void joint_innovation(int robot, const std::vector<Observation>& obs, const std::vector<Pairing>& pairs,
                        Eigen::VectorXd& nu, Eigen::MatrixXd& s, Eigen::MatrixXd* b,
                        std::vector<typename Model::Prediction>* preds_out = nullptr) const;
  // B = P H^T (from the robot and the landmark columns only) and S = H B + R of the pairs' predictions
  void innovation_covariance(int robot, const std::vector<Observation>& obs, const std::vector<Pairing>& pairs,
                             const std::vector<typename Model::Prediction>& preds, Eigen::MatrixXd& s,
                             Eigen::MatrixXd& b) const;
  // the iterated update's relinearisation: from the gain and innovation of the last linearisation,
  // the next iterate of the robot and the paired landmarks, and at it the predictions, the
  // innovation z - h(x_i) - H_i (x_0 - x_i), S, its factor and B; false (nothing changed) when it
  // has converged or cannot go on
  bool relinearise(int robot, const std::vector<Observation>& obs, const std::vector<Pairing>& pairs,
                   const Eigen::Vector3d& xr0, const std::vector<LandmarkVector>& m0, Eigen::Vector3d& xr,
                   std::vector<LandmarkVector>& m, Eigen::VectorXd& nu, Eigen::MatrixXd& s,
                   Eigen::LLT<Eigen::MatrixXd>& llt);
  EkfUpdateStats batch_update(int robot, const std::vector<Observation>& obs, const std::vector<Pairing>& pairs);
  // batch_update in options_.update_steps relinearised fractions (the recursive update filter)
  EkfUpdateStats recursive_update(int robot, const std::vector<Observation>& obs, const std::vector<Pairing>& pairs);
  void add_landmark(int robot, const Observation& obs);
  // the unscented transform of the inverse model over the measurement noise: the new landmark's
  // mean and the noise's share of its covariance; false (and nothing written) where a sigma point
  // cannot be inverted
  bool unscented_inverse(const Eigen::Vector3d& pose, const typename Model::Measurement& z,
                         const typename Model::MeasurementCovariance& noise, LandmarkVector& mean,
                         LandmarkCovariance& from_noise) const;
  // reads of the symmetric P from its lower triangle: a small block anywhere, and whole columns
  template <int R, int C> Eigen::Matrix<double, R, C> symmetric_block(int row, int col) const;
  Eigen::MatrixXd symmetric_columns(int col, int width) const;

  JointEkfOptions options_;
  Model model_;
  int robots_ = 0;
  int n_ = 0;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;  // capacity x capacity; only the lower triangle of the top-left n_ x n_ is used
  std::vector<LandmarkInfo> landmarks_;
  std::map<int, int> by_true_id_;  // for known association
  std::vector<Eigen::Vector3d> propagated_;  // per robot, the pose its last prediction gave
  Eigen::MatrixXd b_, k_, c_;       // scratch of the batch update, kept to avoid reallocation
  std::vector<int> last_update_landmarks_;
};

// ---------------------------------------------------------------------------------------------

template <class Model> void JointEkf<Model>::initialize(const std::vector<Pose2>& start_poses) {
  robots_ = static_cast<int>(start_poses.size());
  n_ = 3 * robots_;
  landmarks_.clear();
  by_true_id_.clear();
  x_.setZero(n_ + kD * 16);
  P_.setZero(n_ + kD * 16, n_ + kD * 16);
  propagated_.clear();
  for (int r = 0; r < robots_; ++r) {
    x_.template segment<3>(3 * r) << start_poses[r].x, start_poses[r].y, start_poses[r].theta;
    propagated_.push_back(x_.template segment<3>(3 * r));
  }
}

template <class Model> void JointEkf<Model>::reserve(int n) {
  if (n <= x_.size()) return;
  const int cap = std::min(std::max(n, 2 * static_cast<int>(x_.size())), 3 * robots_ + kD * options_.max_landmarks);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(cap);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(cap, cap);
  x.head(n_) = x_.head(n_);
  p.topLeftCorner(n_, n_) = P_.topLeftCorner(n_, n_);
  x_.swap(x);
  P_.swap(p);
}

template <class Model>
void JointEkf<Model>::predict(int robot, const Pose2& new_pose, const Eigen::Matrix3d& f_current, const Eigen::Matrix3d& q) {
  const int r = 3 * robot;
  Eigen::Matrix3d f = f_current;
  if (options_.first_estimate_jacobians) {
    // the displacement from the last propagated pose instead of the updated one: the position
    // terms of F then telescope along the trajectory, as the unobservable heading needs
    f(0, 2) = -(new_pose.y - propagated_[robot].y());
    f(1, 2) = new_pose.x - propagated_[robot].x();
  }
  propagated_[robot] << new_pose.x, new_pose.y, new_pose.theta;
  // rows of the robot: F P_r,: (covers the other robots and every landmark), stored in the lower triangle
  const Eigen::MatrixXd rows = f * symmetric_columns(r, 3).transpose();
  P_.block(r, 0, 3, r) = rows.leftCols(r);
  P_.block(r + 3, r, n_ - r - 3, 3) = rows.rightCols(n_ - r - 3).transpose();
  Eigen::Matrix3d prr = rows.template block<3, 3>(0, r) * f.transpose() + q;
  P_.template block<3, 3>(r, r) = 0.5 * (prr + prr.transpose());
  x_.template segment<3>(r) << new_pose.x, new_pose.y, new_pose.theta;
}

template <class Model>
void JointEkf<Model>::predict(int robot, const OdometryIncrement& inc, const OdometryConfig& noise) {
  const Pose2 p = pose(robot);
  const double h = p.theta + inc.rot1, c = std::cos(h), s = std::sin(h), t = inc.trans;
  Eigen::Matrix3d f;
  f << 1.0, 0.0, -t * s,
      0.0, 1.0, t * c,
      0.0, 0.0, 1.0;
  // d(pose)/d(rot1, trans, rot2)
  Eigen::Matrix3d g;
  g << -t * s, c, 0.0,
      t * c, s, 0.0,
      1.0, 0.0, 1.0;
  const Eigen::Vector3d sd = odometry_noise_stddev(inc, noise);
  const Eigen::Matrix3d q = g * sd.cwiseAbs2().asDiagonal() * g.transpose();
  predict(robot, apply_increment(p, inc), f, q);
}

template <class Model>
void JointEkf<Model>::predict_velocity(int robot, double v, double w, double dt, const Eigen::Matrix2d& vw_covariance) {
  const Pose2 p = pose(robot);
  const double mid = p.theta + 0.5 * w * dt, c = std::cos(mid), s = std::sin(mid);
  Eigen::Matrix3d f;
  f << 1.0, 0.0, -v * dt * s,
      0.0, 1.0, v * dt * c,
      0.0, 0.0, 1.0;
  Eigen::Matrix<double, 3, 2> g;
  g << dt * c, -0.5 * v * dt * dt * s,
      dt * s, 0.5 * v * dt * dt * c,
      0.0, dt;
  predict(robot, unicycle_step(p, v, w, dt), f, g * vw_covariance * g.transpose());
}

template <class Model>
void JointEkf<Model>::individual_distances(int robot, const std::vector<Observation>& obs, double bound,
                                           Eigen::MatrixXd& d2) const {
  const int q = static_cast<int>(obs.size()), m = landmarks();
  d2.setConstant(q, m, std::numeric_limits<double>::infinity());
  const int r = 3 * robot;
  const Eigen::Vector3d xr = pose_vector(robot);
  const Eigen::Matrix3d prr = pose_covariance(robot);
  for (int j = 0; j < m; ++j) {
    const int l = landmark_row(j);
    const auto pred = predict_landmark(robot, xr, j);
    if (!pred.valid) continue;
    const Eigen::Matrix<double, 3, kD> prl = P_.template block<kD, 3>(l, r).transpose();
    const Eigen::Matrix<double, kK, kD> cross = pred.h_r * prl * pred.h_m.transpose();
    // S without R depends only on the pose and the landmark, so it is shared by every observation
    const Eigen::Matrix<double, kK, kK> s0 = pred.h_r * prr * pred.h_r.transpose() + cross + cross.transpose() +
                                             pred.h_m * landmark_covariance(j) * pred.h_m.transpose();
    const double trace0 = s0.trace();
    for (int i = 0; i < q; ++i) {
      const auto nu = model_.innovation(model_.measurement(obs[i]), pred.h);
      const auto rc = model_.covariance(obs[i]);
      // D^2 >= |nu|^2 / lambda_max(S) >= |nu|^2 / trace(S)
      if (nu.squaredNorm() > bound * (trace0 + rc.trace())) continue;
      const Eigen::Matrix<double, kK, kK> s = s0 + rc;
      d2(i, j) = nu.dot(s.ldlt().solve(nu));
    }
  }
}

template <class Model>
void JointEkf<Model>::joint_innovation(int robot, const std::vector<Observation>& obs, const std::vector<Pairing>& pairs,
                                       Eigen::VectorXd& nu, Eigen::MatrixXd& s, Eigen::MatrixXd* b,
                                       std::vector<typename Model::Prediction>* preds_out) const {
  const int q = static_cast<int>(pairs.size()), r = 3 * robot;
  const Eigen::Vector3d xr = pose_vector(robot);
  nu.resize(kK * q);
  std::vector<typename Model::Prediction> preds;
  preds.reserve(q);
  for (int a = 0; a < q; ++a) {
    preds.push_back(predict_landmark(robot, xr, pairs[a].landmark));
    nu.template segment<kK>(kK * a) = model_.innovation(model_.measurement(obs[pairs[a].observation]), preds[a].h);
  }
  if (b) {
    innovation_covariance(robot, obs, pairs, preds, s, *b);
    if (preds_out) *preds_out = std::move(preds);
    return;
  }
  // only the blocks of P between this robot and the paired landmarks (for JCBB)
  s.resize(kK * q, kK * q);
  for (int a = 0; a < q; ++a) {
    const int la = landmark_row(pairs[a].landmark);
    for (int c = 0; c < q; ++c) {
      const int lc = landmark_row(pairs[c].landmark);
      const auto& pa = preds[a];
      const auto& pc = preds[c];
      s.template block<kK, kK>(kK * a, kK * c) =
          pa.h_r * symmetric_block<3, 3>(r, r) * pc.h_r.transpose() +
          pa.h_r * symmetric_block<3, kD>(r, lc) * pc.h_m.transpose() +
          pa.h_m * symmetric_block<kD, 3>(la, r) * pc.h_r.transpose() +
          pa.h_m * symmetric_block<kD, kD>(la, lc) * pc.h_m.transpose();
    }
  }
  for (int a = 0; a < q; ++a) s.template block<kK, kK>(kK * a, kK * a) += model_.covariance(obs[pairs[a].observation]);
}

template <class Model>
void JointEkf<Model>::innovation_covariance(int robot, const std::vector<Observation>& obs,
                                            const std::vector<Pairing>& pairs,
                                            const std::vector<typename Model::Prediction>& preds, Eigen::MatrixXd& s,
                                            Eigen::MatrixXd& b) const {
  const int q = static_cast<int>(pairs.size()), r = 3 * robot;
  s.resize(kK * q, kK * q);
  b.resize(n_, kK * q);
  const Eigen::MatrixXd robot_columns = symmetric_columns(r, 3);
  for (int a = 0; a < q; ++a) {
    const int l = landmark_row(pairs[a].landmark);
    b.middleCols(kK * a, kK).noalias() = robot_columns * preds[a].h_r.transpose();
    b.middleCols(kK * a, kK).noalias() += symmetric_columns(l, kD) * preds[a].h_m.transpose();
  }
  for (int a = 0; a < q; ++a) {
    const int l = landmark_row(pairs[a].landmark);
    for (int c = 0; c < q; ++c)
      s.template block<kK, kK>(kK * a, kK * c) = preds[a].h_r * b.template block<3, kK>(r, kK * c) +
                                                 preds[a].h_m * b.template block<kD, kK>(l, kK * c);
  }
  for (int a = 0; a < q; ++a) s.template block<kK, kK>(kK * a, kK * a) += model_.covariance(obs[pairs[a].observation]);
}

template <class Model>
bool JointEkf<Model>::relinearise(int robot, const std::vector<Observation>& obs, const std::vector<Pairing>& pairs,
                                  const Eigen::Vector3d& xr0, const std::vector<LandmarkVector>& m0,
                                  Eigen::Vector3d& xr, std::vector<LandmarkVector>& m, Eigen::VectorXd& nu,
                                  Eigen::MatrixXd& s, Eigen::LLT<Eigen::MatrixXd>& llt) {
  const int q = static_cast<int>(pairs.size()), r = 3 * robot;
  // x_(i+1) = x_0 + K_i nu_i on the rows the linearisation reads
  Eigen::Vector3d xr_next = xr0 + k_.template middleRows<3>(r) * nu;
  xr_next.z() = wrap_angle(xr_next.z());
  std::vector<LandmarkVector> m_next(q);
  double change = std::abs(wrap_angle(xr_next.z() - xr.z())) + (xr_next.template head<2>() - xr.template head<2>()).norm();
  for (int a = 0; a < q; ++a) {
    m_next[a] = m0[a] + k_.template middleRows<kD>(landmark_row(pairs[a].landmark)) * nu;
    change = std::max(change, (m_next[a] - m[a]).norm());
  }
  // converged: a millimetre (or a milliradian) changes no Jacobian that matters
  if (change < 1e-3) return false;
  std::vector<typename Model::Prediction> preds;
  preds.reserve(q);
  Eigen::VectorXd nu_next(kK * q);
  Eigen::Vector3d dr = xr0 - xr_next;
  dr.z() = wrap_angle(dr.z());
  for (int a = 0; a < q; ++a) {
    preds.push_back(predict_landmark_at(robot, xr_next, m_next[a], pairs[a].landmark));
    if (!preds.back().valid) return false;
    nu_next.template segment<kK>(kK * a) =
        model_.innovation(model_.measurement(obs[pairs[a].observation]), preds[a].h) -
        (preds[a].h_r * dr + preds[a].h_m * (m0[a] - m_next[a]));
  }
  // nothing of the last linearisation changes unless this one can be used
  Eigen::MatrixXd s_next, b_next;
  innovation_covariance(robot, obs, pairs, preds, s_next, b_next);
  Eigen::LLT<Eigen::MatrixXd> llt_next(s_next);
  if (llt_next.info() != Eigen::Success) return false;
  k_ = llt_next.solve(b_next.transpose()).transpose();
  llt = std::move(llt_next);
  b_.swap(b_next);
  s.swap(s_next);
  xr = xr_next;
  m.swap(m_next);
  nu.swap(nu_next);
  return true;
}

template <class Model>
double JointEkf<Model>::joint_distance(int robot, const std::vector<Observation>& obs,
                                       const std::vector<int>& hypothesis) const {
  std::vector<Pairing> pairs;
  for (int i = 0; i < static_cast<int>(hypothesis.size()); ++i)
    if (hypothesis[i] >= 0) pairs.push_back({i, hypothesis[i]});
  if (pairs.empty()) return 0.0;
  Eigen::VectorXd nu;
  Eigen::MatrixXd s;
  joint_innovation(robot, obs, pairs, nu, s, nullptr);
  return nu.dot(s.ldlt().solve(nu));
}

template <class Model>
typename JointEkf<Model>::AssociationResult JointEkf<Model>::associate(int robot, const std::vector<Observation>& obs) const {
  const int q = static_cast<int>(obs.size());
  AssociationResult out;
  out.match.assign(q, -1);
  out.is_new.assign(q, 0);
  if (q == 0) return out;
  if (options_.association == Association::kKnown) {
    std::vector<char> used(landmarks(), 0);
    for (int i = 0; i < q; ++i) {
      const auto it = by_true_id_.find(Model::landmark_id(obs[i]));
      if (it != by_true_id_.end() && !predict_landmark(robot, pose_vector(robot), it->second).valid) continue;
      if (it == by_true_id_.end()) {
        // the same new id twice in one step: the first creates it, the second is left out
        bool seen_before = false;
        for (int e = 0; e < i; ++e) seen_before = seen_before || Model::landmark_id(obs[e]) == Model::landmark_id(obs[i]);
        out.is_new[i] = !seen_before;
      } else if (!used[it->second]) {
        out.match[i] = it->second;
        used[it->second] = 1;
      }
    }
    return out;
  }
  const double gate = chi2_quantile(options_.gate_quantile, kK);
  const double new_gate = chi2_quantile(options_.new_landmark_quantile, kK);
  Eigen::MatrixXd d2;
  individual_distances(robot, obs, std::max(gate, new_gate), d2);
  if (options_.association == Association::kAppearance) {
    // descriptor distances where the geometry could pass (an observation or a landmark without
    // a descriptor is compared by geometry alone)
    Eigen::MatrixXd dd = Eigen::MatrixXd::Constant(q, landmarks(), std::numeric_limits<double>::infinity());
    for (int i = 0; i < q; ++i) {
      const Descriptor* od = Model::descriptor(obs[i]);
      for (int j = 0; j < landmarks(); ++j) {
        if (!std::isfinite(d2(i, j))) continue;
        const Descriptor& ld = landmarks_[j].descriptor;
        dd(i, j) = od && ld.size() > 0 ? descriptor_distance(*od, ld) : 0.0;
      }
    }
    out.match = associate_appearance(d2, dd, gate, options_.descriptor_threshold,
                                     options_.nearest_by == NearestBy::kDescriptor);
    // new only when no landmark that looks the same lies within the new-landmark gate
    for (int i = 0; i < q; ++i) {
      if (out.match[i] >= 0) continue;
      bool explained = false;
      for (int j = 0; j < landmarks() && !explained; ++j)
        explained = dd(i, j) < options_.descriptor_threshold && d2(i, j) <= new_gate;
      out.is_new[i] = !explained;
    }
    return out;
  }
  if (options_.association == Association::kNearestNeighbour) {
    out.match = associate_nearest_neighbour(d2, gate);
  } else {
    out.match = associate_jcbb(d2, gate, options_.gate_quantile, kK,
                               [&](const std::vector<int>& h) { return joint_distance(robot, obs, h); });
  }
  for (int i = 0; i < q; ++i)
    if (out.match[i] < 0) out.is_new[i] = landmarks() == 0 || d2.row(i).minCoeff() > new_gate;
  return out;
}

template <class Model>
EkfUpdateStats JointEkf<Model>::update(int robot, const std::vector<Observation>& obs) {
  EkfUpdateStats stats;
  last_update_landmarks_.clear();
  const int q = static_cast<int>(obs.size());
  if (q == 0) return stats;
  const AssociationResult a = associate(robot, obs);
  const std::vector<int>& match = a.match;
  const std::vector<char>& is_new = a.is_new;
  std::vector<Pairing> pairs;
  for (int i = 0; i < q; ++i)
    if (match[i] >= 0) pairs.push_back({i, match[i]});
  if (!pairs.empty()) stats = batch_update(robot, obs, pairs);
  for (const auto& p : pairs) {
    LandmarkInfo& l = landmarks_[p.landmark];
    last_update_landmarks_.push_back(p.landmark);
    ++l.sightings;
    if (const Descriptor* d = Model::descriptor(obs[p.observation]); d && d->size() == l.descriptor.size()) {
      ++l.descriptor_samples;
      l.descriptor += (*d - l.descriptor) / l.descriptor_samples;
    }
    (l.true_id == Model::landmark_id(obs[p.observation]) ? stats.true_matches : stats.false_matches) += 1;
  }
  for (int i = 0; i < q; ++i) {
    if (match[i] >= 0) continue;
    const bool held = by_true_id_.count(Model::landmark_id(obs[i])) > 0;
    stats.missed_matches += held;
    if (is_new[i] && Model::depth(obs[i]) > options_.max_new_depth) {
      ++stats.rejected;
    } else if (is_new[i] && landmarks() < options_.max_landmarks) {
      stats.duplicates += held;
      last_update_landmarks_.push_back(landmarks());
      add_landmark(robot, obs[i]);
      ++stats.new_landmarks;
    } else {
      stats.capacity_rejected += is_new[i];
      ++stats.rejected;
    }
  }
  return stats;
}

template <class Model>
EkfUpdateStats JointEkf<Model>::batch_update(int robot, const std::vector<Observation>& obs,
                                             const std::vector<Pairing>& pairs) {
  EkfUpdateStats stats;
  if (options_.update_steps > 1 && P_(3 * robot + 2, 3 * robot + 2) > options_.recursive_heading_sd * options_.recursive_heading_sd)
    return recursive_update(robot, obs, pairs);
  Eigen::VectorXd nu;
  Eigen::MatrixXd s;
  joint_innovation(robot, obs, pairs, nu, s, &b_);
  Eigen::LLT<Eigen::MatrixXd> llt(s);
  // K = B S^-1
  k_ = llt.solve(b_.transpose()).transpose();
  stats.matched = static_cast<int>(pairs.size());
  stats.nis = nu.dot(llt.solve(nu));  // of the prior's linearisation, as the gates see it
  stats.nis_dof = static_cast<int>(nu.size());
  if (options_.update_iterations > 1) {
    const Eigen::Vector3d xr0 = pose_vector(robot);
    std::vector<LandmarkVector> m0;
    for (const auto& p : pairs) m0.push_back(landmark(p.landmark));
    Eigen::Vector3d xr = xr0;
    std::vector<LandmarkVector> m = m0;
    for (int i = 1; i < options_.update_iterations; ++i)
      if (!relinearise(robot, obs, pairs, xr0, m0, xr, m, nu, s, llt)) break;
  }
  x_.head(n_).noalias() += k_ * nu;
  for (int r = 0; r < robots_; ++r) x_[3 * r + 2] = wrap_angle(x_[3 * r + 2]);
  // Joseph form expanded with S = H P H^T + R, valid for any gain:
  //   (I - KH) P (I - KH)^T + K R K^T = P - K B^T - B K^T + K S K^T = P - K C^T - C K^T,
  // C = B - K S / 2, a symmetric rank-2kq update; the plain form is P - K B^T
  auto p = P_.topLeftCorner(n_, n_);
  if (options_.joseph) {
    c_.noalias() = b_ - 0.5 * (k_ * s);
    p.template triangularView<Eigen::Lower>() -= k_ * c_.transpose();
    p.template triangularView<Eigen::Lower>() -= c_ * k_.transpose();
  } else {
    // K B^T = W W^T with W = B L^-T (S = L L^T): a rank-kq downdate, half the Joseph form's flops
    c_ = llt.matrixL().solve(b_.transpose()).transpose();
    p.template selfadjointView<Eigen::Lower>().rankUpdate(c_, -1.0);
  }
  return stats;
}

template <class Model>
EkfUpdateStats JointEkf<Model>::recursive_update(int robot, const std::vector<Observation>& obs,
                                                 const std::vector<Pairing>& pairs) {
  // Zanetti (2012): with e the state error and v the measurement noise, each fraction is the
  // update of gain gamma_i G W^-1, G = P H^T + C, W = H P H^T + R + H C + C^T H^T, where
  // C = E[e v^T] is the correlation the earlier fractions left between state and noise (they used
  // the same z); then P <- P - (2 gamma - gamma^2) G W^-1 G^T and C <- C - K (H C + R)
  EkfUpdateStats stats;
  const int steps = options_.update_steps, q = static_cast<int>(pairs.size()), m = kK * q, r = 3 * robot;
  Eigen::VectorXd nu;
  Eigen::MatrixXd s, hc(m, m), corr = Eigen::MatrixXd::Zero(n_, m);
  std::vector<typename Model::Prediction> preds;
  auto p = P_.topLeftCorner(n_, n_);
  for (int i = 1; i <= steps; ++i) {
    joint_innovation(robot, obs, pairs, nu, s, &b_, &preds);
    for (int a = 0; a < q; ++a) {
      const int l = landmark_row(pairs[a].landmark);
      hc.middleRows(kK * a, kK).noalias() = preds[a].h_r * corr.middleRows(r, 3) + preds[a].h_m * corr.middleRows(l, kD);
    }
    b_ += corr;                                       // G
    const Eigen::MatrixXd w = s + hc + hc.transpose();  // W
    const Eigen::LLT<Eigen::MatrixXd> llt(w);
    if (i == 1) {  // C = 0, so W = S: the prior's linearisation, as the gates see it
      stats.matched = q;
      stats.nis = nu.dot(llt.solve(nu));
      stats.nis_dof = m;
    }
    if (llt.info() != Eigen::Success) break;  // the health check reports the covariance
    const double gamma = 1.0 / (steps - i + 1);
    k_ = gamma * llt.solve(b_.transpose()).transpose();
    x_.head(n_).noalias() += k_ * nu;
    for (int rr = 0; rr < robots_; ++rr) x_[3 * rr + 2] = wrap_angle(x_[3 * rr + 2]);
    c_ = llt.matrixL().solve(b_.transpose()).transpose();
    p.template selfadjointView<Eigen::Lower>().rankUpdate(c_, -(2.0 * gamma - gamma * gamma));
    if (i == steps) break;
    for (int a = 0; a < q; ++a) hc.template block<kK, kK>(kK * a, kK * a) += model_.covariance(obs[pairs[a].observation]);
    corr.noalias() -= k_ * hc;
  }
  return stats;
}

template <class Model>
template <int R, int C>
Eigen::Matrix<double, R, C> JointEkf<Model>::symmetric_block(int row, int col) const {
  Eigen::Matrix<double, R, C> m;
  for (int b = 0; b < C; ++b)
    for (int a = 0; a < R; ++a) m(a, b) = row + a >= col + b ? P_(row + a, col + b) : P_(col + b, row + a);
  return m;
}

template <class Model> Eigen::MatrixXd JointEkf<Model>::symmetric_columns(int col, int width) const {
  Eigen::MatrixXd c(n_, width);
  const int below = n_ - col - width;
  c.topRows(col) = P_.block(col, 0, width, col).transpose();
  for (int b = 0; b < width; ++b)
    for (int a = 0; a < width; ++a) c(col + a, b) = a >= b ? P_(col + a, col + b) : P_(col + b, col + a);
  c.bottomRows(below) = P_.block(col + width, col, below, width);
  return c;
}

template <class Model> void JointEkf<Model>::add_landmark(int robot, const Observation& obs) {
  const int r = 3 * robot, l = n_;
  reserve(n_ + kD);
  const Eigen::Vector3d pose = pose_vector(robot);
  const typename Model::Measurement z = model_.measurement(obs);
  const typename Model::MeasurementCovariance noise = model_.covariance(obs);
  auto inv = model_.inverse(pose, z);
  LandmarkCovariance from_noise = inv.j_z * noise * inv.j_z.transpose();
  const bool moved = options_.unscented_landmark_init && unscented_inverse(pose, z, noise, inv.m, from_noise);
  // both models rotate a robot-frame point about the robot, so the heading column is the landmark
  // about the robot turned a quarter: at the propagated pose with FEJ, as the later first-estimate
  // Jacobians of this landmark will have it (the unobservable heading stays unobservable through
  // the augmentation); else at the estimate, which the inverse model already used unless the
  // unscented mean moved the landmark
  if (options_.first_estimate_jacobians || moved) {
    const Eigen::Vector3d& about = options_.first_estimate_jacobians ? propagated_[robot] : pose;
    inv.j_r(0, 2) = -(inv.m.y() - about.y());
    inv.j_r(1, 2) = inv.m.x() - about.x();
  }
  // P_m,x = J_r P_r,x and P_mm = J_r P_rr J_r^T + J_z R J_z^T (reference 4.1)
  const Eigen::Matrix<double, kD, Eigen::Dynamic> cross = inv.j_r * symmetric_columns(r, 3).transpose();
  n_ += kD;
  P_.block(l, 0, kD, l) = cross;
  LandmarkCovariance pmm = cross.template block<kD, 3>(0, r) * inv.j_r.transpose() + from_noise;
  P_.template block<kD, kD>(l, l) = 0.5 * (pmm + pmm.transpose());
  x_.template segment<kD>(l) = inv.m;
  by_true_id_.emplace(Model::landmark_id(obs), landmarks());
  const Descriptor* d = Model::descriptor(obs);
  landmarks_.push_back({Model::landmark_id(obs), 1, inv.m, d ? *d : Descriptor(), d ? 1 : 0});
}

template <class Model>
bool JointEkf<Model>::unscented_inverse(const Eigen::Vector3d& pose, const typename Model::Measurement& z,
                                         const typename Model::MeasurementCovariance& noise, LandmarkVector& mean,
                                         LandmarkCovariance& from_noise) const {
  // 2k points z +- sqrt(k) L e_i, weights 1 / (2k) (kappa = 0: Julier and Uhlmann's 3 - k for the
  // stereo k = 3); the linearised values stay where a point cannot be inverted
  const Eigen::LLT<typename Model::MeasurementCovariance> llt(noise);
  if (llt.info() != Eigen::Success) return false;
  const typename Model::MeasurementCovariance spread = std::sqrt(static_cast<double>(kK)) * llt.matrixL().toDenseMatrix();
  std::array<LandmarkVector, 2 * kK> points;
  for (int i = 0; i < kK; ++i)
    for (int sign = 0; sign < 2; ++sign) {
      const typename Model::Measurement zi = sign ? (z - spread.col(i)).eval() : (z + spread.col(i)).eval();
      if (!model_.invertible(zi)) return false;
      points[2 * i + sign] = model_.inverse(pose, zi).m;
    }
  LandmarkVector m = LandmarkVector::Zero();
  for (const LandmarkVector& p : points) m += p;
  m /= 2.0 * kK;
  LandmarkCovariance c = LandmarkCovariance::Zero();
  for (const LandmarkVector& p : points) c.noalias() += (p - m) * (p - m).transpose();
  mean = m;
  from_noise = c / (2.0 * kK);
  return true;
}

template <class Model> std::string JointEkf<Model>::health_problem() const {
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(x_[i])) return "non-finite state at row " + std::to_string(i);
    const double v = P_(i, i);
    if (!std::isfinite(v)) return "non-finite variance at row " + std::to_string(i);
    if (v < -1e-12) return "negative variance " + std::to_string(v) + " at row " + std::to_string(i);
  }
  // the marginal of every robot and every landmark must stay a covariance; the whole matrix is
  // not factorised each step (O(n^3) for up to 3000 rows), its blocks are (O(n))
  for (int r = 0; r < robots_; ++r)
    if (const std::string p = covariance_problem(pose_covariance(r)); !p.empty())
      return "pose covariance of robot " + std::to_string(r) + " " + p;
  for (int i = 0; i < landmarks(); ++i)
    if (const std::string p = covariance_problem(landmark_covariance(i)); !p.empty())
      return "covariance of landmark " + std::to_string(i) + " " + p;
  return {};
}

// Both models are instantiated once, in joint_ekf.cpp: each file that uses the filter would
// otherwise compile all of it again.
extern template class JointEkf<StereoModel>;
extern template class JointEkf<RangeBearingModel>;

}  // namespace explora
