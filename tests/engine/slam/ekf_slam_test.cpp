#include "slam/ekf_slam.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "explora/config.h"
#include "explora/error.h"
#include "explora/rng.h"
#include "slam/data_association.h"

namespace explora {
namespace {

Eigen::Vector3d vec(const Pose2& p) { return {p.x, p.y, p.theta}; }
Pose2 pose(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// central differences of a pose-valued function, wrapping the heading difference
template <int Cols, class F> Eigen::Matrix<double, 3, Cols> numeric_pose_jacobian(F f, const Eigen::Matrix<double, Cols, 1>& x) {
  constexpr double h = 1e-6;
  Eigen::Matrix<double, 3, Cols> j;
  for (int c = 0; c < Cols; ++c) {
    Eigen::Matrix<double, Cols, 1> a = x, b = x;
    a[c] += h;
    b[c] -= h;
    Eigen::Vector3d d = f(a) - f(b);
    d.z() = wrap_angle(d.z());
    j.col(c) = d / (2 * h);
  }
  return j;
}

TEST(EkfSlam, PredictionPropagatesWithTheMotionJacobians) {
  OdometryConfig noise;
  JointEkf<StereoModel> ekf;
  ekf.initialize({Pose2{0.5, -1.0, 0.3}});
  const OdometryIncrement a{0.2, 0.5, -0.1}, b{-0.4, 0.3, 0.25};
  ekf.predict(0, a, noise);
  const Eigen::Matrix3d p1 = ekf.pose_covariance(0);
  const Pose2 x1 = ekf.pose(0);
  ekf.predict(0, b, noise);

  // F and G of the second step by numerical differentiation of apply_increment
  const auto f = numeric_pose_jacobian<3>([&](const Eigen::Vector3d& x) { return vec(apply_increment(pose(x), b)); }, vec(x1));
  const auto g = numeric_pose_jacobian<3>(
      [&](const Eigen::Vector3d& u) { return vec(apply_increment(x1, {u.x(), u.y(), u.z()})); },
      Eigen::Vector3d(b.rot1, b.trans, b.rot2));
  const Eigen::Vector3d sd = odometry_noise_stddev(b, noise);
  const Eigen::Matrix3d expected = f * p1 * f.transpose() + g * sd.cwiseAbs2().asDiagonal() * g.transpose();
  EXPECT_LT((ekf.pose_covariance(0) - expected).norm(), 1e-9);
  EXPECT_LT((vec(ekf.pose(0)) - vec(apply_increment(x1, b))).norm(), 1e-12);

  // the velocity model the same way
  const double v = 0.3, w = 0.2, dt = 0.5;
  const Eigen::Matrix2d m = Eigen::Vector2d(0.01, 0.004).asDiagonal();
  const Pose2 x2 = ekf.pose(0);
  const Eigen::Matrix3d p2 = ekf.pose_covariance(0);
  ekf.predict_velocity(0, v, w, dt, m);
  const auto fv = numeric_pose_jacobian<3>([&](const Eigen::Vector3d& x) { return vec(unicycle_step(pose(x), v, w, dt)); }, vec(x2));
  const auto gv = numeric_pose_jacobian<2>([&](const Eigen::Vector2d& u) { return vec(unicycle_step(x2, u.x(), u.y(), dt)); },
                                      Eigen::Vector2d(v, w));
  EXPECT_LT((ekf.pose_covariance(0) - (fv * p2 * fv.transpose() + gv * m * gv.transpose())).norm(), 1e-9);
}

// a stereo observation of landmark `id` at these pixels, with the robot-frame point the camera
// back-projects from them (what simulate_stereo records)
StereoObservation stereo_observation(int id, const Eigen::Vector3d& pixel, const CameraConfig& camera) {
  StereoObservation o;
  o.landmark_id = id;
  o.pixel = pixel;
  o.point = stereo_back_project(pixel, camera) + Eigen::Vector3d(camera.offset_x, camera.offset_y, camera.offset_z);
  return o;
}

// odometry noise with the four alphas of reference 1.3 (std-linear)
OdometryConfig odometry_noise(double alpha1, double alpha2, double alpha3, double alpha4) {
  OdometryConfig noise;
  noise.alpha1 = alpha1;
  noise.alpha2 = alpha2;
  noise.alpha3 = alpha3;
  noise.alpha4 = alpha4;
  return noise;
}

TEST(EkfSlam, OneLandmarkUpdateMatchesHandComputation) {
  const OdometryConfig noise = odometry_noise(0.0, 0.1, 0.2, 0.0);
  JointEkf<StereoModel> ekf(JointEkfOptions{Association::kKnown, 0.99, 0.9999, 1, 10, true});
  ekf.initialize({Pose2{0, 0, 0}});
  // 1 m straight ahead: sd = (0.1, 0.2, 0.1), G = [0 1 0; 1 0 0; 1 0 1], so P_rr = G Q G^T
  ekf.predict(0, OdometryIncrement{0.0, 1.0, 0.0}, noise);
  Eigen::Matrix3d prr;
  prr << 0.04, 0, 0,  //
      0, 0.01, 0.01,  //
      0, 0.01, 0.02;
  EXPECT_LT((ekf.pose_covariance(0) - prr).norm(), 1e-12);

  // first sighting at z = (2, 0, 0.5) from (1, 0, 0): m = (3, 0, 0.5), J_r = [1 0 0; 0 1 2; 0 0 0],
  // P_mr = J_r P_rr, P_mm = J_r P_rr J_r^T + R
  ekf.update(0, {{5, {2.0, 0.0, 0.5}, 0.01 * Eigen::Matrix3d::Identity()}});
  Eigen::Matrix<double, 6, 6> p;
  p << 0.04, 0, 0, 0.04, 0, 0,  //
      0, 0.01, 0.01, 0, 0.03, 0,  //
      0, 0.01, 0.02, 0, 0.05, 0,  //
      0.04, 0, 0, 0.05, 0, 0,  //
      0, 0.03, 0.05, 0, 0.14, 0,  //
      0, 0, 0, 0, 0, 0.01;
  Eigen::Matrix<double, 6, 1> x;
  x << 1, 0, 0, 3, 0, 0.5;
  ASSERT_EQ(ekf.state_size(), 6);
  EXPECT_LT((ekf.covariance() - p).norm(), 1e-12);
  EXPECT_LT((ekf.mean() - x).norm(), 1e-12);

  // second sighting: h = (2, 0, 0.5), H = [H_r H_m] with H_r = [-1 0 0; 0 -1 -2; 0 0 0], H_m = I
  const Eigen::Vector3d z(2.1, 0.05, 0.45);
  const Eigen::Matrix3d r = Eigen::Vector3d(0.02, 0.01, 0.03).asDiagonal();
  Eigen::Matrix<double, 3, 6> h;
  h << -1, 0, 0, 1, 0, 0,  //
      0, -1, -2, 0, 1, 0,  //
      0, 0, 0, 0, 0, 1;
  const Eigen::Vector3d nu = z - Eigen::Vector3d(2.0, 0.0, 0.5);
  const Eigen::Matrix3d s = h * p * h.transpose() + r;
  // by hand: S = diag(0.03, 0.06, 0.04) + R ... with the cross terms, S_xx = 0.04 - 2 * 0.04 + 0.05 + 0.02
  EXPECT_NEAR(s(0, 0), 0.03, 1e-12);
  const Eigen::Matrix<double, 6, 3> k = p * h.transpose() * s.inverse();
  const Eigen::Matrix<double, 6, 6> ikh = Eigen::Matrix<double, 6, 6>::Identity() - k * h;
  const Eigen::Matrix<double, 6, 6> p_new = ikh * p * ikh.transpose() + k * r * k.transpose();
  const Eigen::Matrix<double, 6, 1> x_new = x + k * nu;

  const EkfUpdateStats st = ekf.update(0, {{5, z, r}});
  EXPECT_EQ(st.matched, 1);
  EXPECT_EQ(st.nis_dof, 3);
  EXPECT_NEAR(st.nis, nu.dot(s.inverse() * nu), 1e-10);
  EXPECT_LT((ekf.mean() - x_new).norm(), 1e-12);
  EXPECT_LT((ekf.covariance() - p_new).norm(), 1e-12);
}

// a robot driving one circle (radius 2 m) among landmarks, with the real odometry noise and
// Gaussian point noise of known covariance
struct LoopSim {
  static constexpr int kSteps = 63;
  OdometryConfig noise;
  std::vector<Eigen::Vector3d> landmarks;
  Eigen::Matrix3d r = Eigen::Vector3d(0.05 * 0.05, 0.04 * 0.04, 0.03 * 0.03).asDiagonal();
  LoopSim() {
    for (int i = 0; i < 8; ++i) {
      const double a = 2 * kPi * i / 8;
      landmarks.emplace_back(3.5 * std::cos(a), 2.0 + 3.5 * std::sin(a), 0.3 + 0.1 * i);
    }
  }
  std::vector<StereoObservation> observe(const Pose2& truth, Rng& rng) const {
    const Eigen::Matrix3d l = r.llt().matrixL();
    std::vector<StereoObservation> out;
    for (int i = 0; i < static_cast<int>(landmarks.size()); ++i) {
      const auto p = StereoModel{}.predict(vec(truth), landmarks[i]).h;
      if (p.head<2>().norm() > 5.0) continue;
      out.push_back({i, p + l * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()), r});
    }
    return out;
  }
};

TEST(EkfSlam, AveragePoseNeesInsideChiSquareBounds) {
  const LoopSim sim;
  const OdometryIncrement step{0.05, 0.2, 0.05};
  // 300 runs: the mean NEES of 60 runs strays just past the bounds at half a loop (3.72 > 3.65) while
  // 1000 runs give 2.98 and 3.02, i.e. consistent; the bounds shrink as 1/sqrt(runs)
  constexpr int kRuns = 300;
  double nees_final = 0.0, nees_mid = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    Rng odo = Rng::stream(1000 + run, StreamKind::kOdometry, 0);
    Rng cam = Rng::stream(1000 + run, StreamKind::kCamera, 0);
    JointEkf<StereoModel> ekf(JointEkfOptions{Association::kKnown, 0.99, 0.9999, 1, 100, true});
    Pose2 truth{0, 0, 0};
    ekf.initialize({truth});
    for (int k = 0; k < LoopSim::kSteps; ++k) {
      truth = apply_increment(truth, step);
      ekf.predict(0, sample_odometry(step, sim.noise, odo), sim.noise);
      ekf.update(0, sim.observe(truth, cam));
      if (k == LoopSim::kSteps / 2 || k == LoopSim::kSteps - 1) {
        Eigen::Vector3d e = vec(ekf.pose(0)) - vec(truth);
        e.z() = wrap_angle(e.z());
        const double nees = e.dot(ekf.pose_covariance(0).inverse() * e);
        (k == LoopSim::kSteps - 1 ? nees_final : nees_mid) += nees / kRuns;
      }
    }
  }
  // two-sided bounds of the mean of kRuns chi-square(3) values (reference 4.4), at 99 % for the
  // four checks together (99.75 % each): at 95 % each, a consistent filter fails one in five
  // builds, and a compiler's different round-off is such a redraw (clang -O1 gave 3.31 > 3.28 at
  // half a loop, g++ -O3 passed)
  const double lo = chi2_quantile(0.00125, 3 * kRuns) / kRuns, hi = chi2_quantile(0.99875, 3 * kRuns) / kRuns;
  EXPECT_GT(nees_final, lo);
  EXPECT_LT(nees_final, hi);
  EXPECT_GT(nees_mid, lo);
  EXPECT_LT(nees_mid, hi);
}

// The iterated update is Gauss-Newton on the MAP cost of one update,
//   J(x) = (x - x0)^T P0^-1 (x - x0) + (z - h(x))^T R^-1 (z - h(x)),
// so with the plain Jacobians its mean is where J's gradient vanishes; the plain EKF's one step is
// not, when the prior is wide and the stereo projection bends over it (a loop closure).
TEST(EkfSlam, IteratedUpdateReachesTheMapEstimateOfAWidePrior) {
  const OdometryConfig noise = odometry_noise(0.0, 0.05, 0.4, 0.0);
  const CameraConfig camera;
  const StereoModel model(StereoModel::Space::kPixel, camera);
  const Eigen::Vector3d landmark(3.0, 0.4, 1.0);
  const auto observation = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& offset_px) {
    return stereo_observation(7, model.predict(from, landmark).h + offset_px, camera);
  };
  const auto map_gradient_norm = [&](int iterations) {
    JointEkfOptions options{Association::kKnown, 0.99, 0.9999, 1, 10, true};
    options.update_iterations = iterations;
    JointEkf<StereoModel> ekf(options, model);
    ekf.initialize({Pose2{0, 0, 0}});
    ekf.predict(0, OdometryIncrement{0.0, 0.5, 0.0}, noise);
    ekf.update(0, {observation(Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0.5, -0.3, 0.4))});
    // a long drive: the pose's prior is wide (0.6 m along the heading), then the landmark again,
    // measured from a true pose 0.5 m short of the estimate
    ekf.predict(0, OdometryIncrement{0.0, 1.5, 0.0}, noise);
    const Eigen::VectorXd x0 = ekf.mean();
    const Eigen::MatrixXd p0 = ekf.covariance();
    const StereoObservation z = observation(Eigen::Vector3d(1.5, 0.05, 0.02), Eigen::Vector3d(0.3, 0.2, -0.2));
    const EkfUpdateStats stats = ekf.update(0, {z});
    EXPECT_EQ(stats.matched, 1);
    const Eigen::VectorXd x = ekf.mean();
    const auto pred = model.predict(x.head<3>(), x.tail<3>());
    Eigen::Matrix<double, 3, 6> h;
    h << pred.h_r, pred.h_m;
    Eigen::VectorXd dx = x - x0;
    dx[2] = wrap_angle(dx[2]);
    const Eigen::VectorXd gradient =
        p0.ldlt().solve(dx) - h.transpose() * model.pixel_covariance.ldlt().solve(z.pixel - pred.h);
    return gradient.norm();
  };
  const double plain = map_gradient_norm(1), iterated = map_gradient_norm(20);
  EXPECT_GT(plain, 1.0);
  EXPECT_LT(iterated, 0.02 * plain) << "plain EKF " << plain;
}

// A loop closure of a wide prior, many times with fresh noise: three landmarks mapped at the
// start, an out-and-back drive of 6 m whose odometry leaves the heading about 10 deg uncertain,
// then the three again in one update. The pose NEES averaged over the runs, just before that
// update (the prior) and after it.
struct LoopClosureNees {
  double prior = 0.0;
  double posterior = 0.0;
};
LoopClosureNees loop_closure_nees(const JointEkfOptions& options, int runs) {
  const CameraConfig camera;
  const StereoModel model(StereoModel::Space::kPixel, camera);
  const OdometryConfig noise = odometry_noise(0.05, 0.08, 0.05, 0.0);
  const std::vector<Eigen::Vector3d> landmarks{{1.8, 0.5, 0.4}, {2.2, -0.6, 0.9}, {1.5, -0.1, 1.3}};
  const Eigen::LLT<Eigen::Matrix3d> pixel_noise(stereo_pixel_covariance(camera));
  Rng rng(20261224);
  const auto observe = [&](const Pose2& truth) {
    std::vector<StereoObservation> out;
    for (int i = 0; i < 3; ++i)
      out.push_back(stereo_observation(i, model.predict(vec(truth), landmarks[i]).h +
                                              pixel_noise.matrixL() * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()),
                                       camera));
    return out;
  };
  const auto nees = [](const JointEkf<StereoModel>& ekf, const Pose2& truth) {
    Eigen::Vector3d e = vec(ekf.pose(0)) - vec(truth);
    e.z() = wrap_angle(e.z());
    return e.dot(ekf.pose_covariance(0).ldlt().solve(e));
  };
  std::vector<OdometryIncrement> drive;
  for (int k = 0; k < 10; ++k) drive.push_back({0.0, 0.3, 0.0});
  drive.push_back({M_PI / 2, 0.0, M_PI / 2});
  for (int k = 0; k < 10; ++k) drive.push_back({0.0, 0.3, 0.0});
  drive.push_back({M_PI / 2, 0.0, M_PI / 2});
  LoopClosureNees out;
  for (int run = 0; run < runs; ++run) {
    JointEkf<StereoModel> ekf(options, model);
    Pose2 truth{0, 0, 0};
    ekf.initialize({truth});
    ekf.update(0, observe(truth));
    for (const OdometryIncrement& inc : drive) {
      truth = apply_increment(truth, inc);
      ekf.predict(0, sample_odometry(inc, noise, rng), noise);
    }
    out.prior += nees(ekf, truth) / runs;
    ekf.update(0, observe(truth));
    out.posterior += nees(ekf, truth) / runs;
  }
  return out;
}

// The plain update linearises the projection once, at a prior mean far from the truth, and more
// than doubles the prior's NEES; the recursive update (Zanetti 2012) takes the same information
// in five relinearised fractions and keeps most of that away. What it leaves is the prior's own
// overconfidence (the prediction's linearisation over a 10 deg heading spread) and FEJ's
// Jacobians, which stay at the first estimates.
TEST(EkfSlam, RecursiveUpdateKeepsMostOfAWidePriorsLoopClosureConsistent) {
  JointEkfOptions options{Association::kKnown, 0.99, 0.9999, 1, 10, true};
  options.first_estimate_jacobians = true;
  constexpr int kRuns = 2000;
  const LoopClosureNees plain = loop_closure_nees(options, kRuns);
  options.update_steps = 5;
  const LoopClosureNees recursive = loop_closure_nees(options, kRuns);
  EXPECT_DOUBLE_EQ(plain.prior, recursive.prior);  // the same noise: only the update differs
  EXPECT_GT(plain.posterior, 2.0 * plain.prior);
  EXPECT_LT(recursive.posterior, 1.4 * recursive.prior);
  EXPECT_LT(recursive.posterior, 0.65 * plain.posterior);
  // below the threshold on the prior heading's deviation the plain update runs: the same numbers
  options.recursive_heading_sd = 1.0;
  const LoopClosureNees gated = loop_closure_nees(options, kRuns);
  EXPECT_DOUBLE_EQ(gated.posterior, plain.posterior);
}

// In the near-linear case (a narrow prior) the fractions add up to the plain update: the
// correlation term C of the fractions makes the same z count once, not five times.
TEST(EkfSlam, RecursiveUpdateOfANarrowPriorIsThePlainUpdate) {
  const CameraConfig camera;
  const StereoModel model(StereoModel::Space::kPixel, camera);
  const OdometryConfig noise = odometry_noise(0.0, 0.001, 0.001, 0.0);
  const Eigen::Vector3d landmark(2.0, 0.3, 0.5);
  const StereoObservation z =
      stereo_observation(3, model.predict(Eigen::Vector3d(0, 0, 0), landmark).h + Eigen::Vector3d(0.4, -0.3, 0.2), camera);
  const auto run = [&](int steps) {
    JointEkfOptions options{Association::kKnown, 0.99, 0.9999, 1, 10, true};
    options.update_steps = steps;
    JointEkf<StereoModel> ekf(options, model);
    ekf.initialize({Pose2{0, 0, 0}});
    ekf.update(0, {z});
    ekf.predict(0, OdometryIncrement{0.0, 0.1, 0.0}, noise);
    ekf.predict(0, OdometryIncrement{0.0, -0.1, 0.0}, noise);
    ekf.update(0, {z});
    return std::make_pair(Eigen::VectorXd(ekf.mean()), Eigen::MatrixXd(ekf.covariance()));
  };
  const auto [x1, p1] = run(1);
  const auto [x5, p5] = run(5);
  EXPECT_LT((x5 - x1).norm(), 1e-6);
  EXPECT_LT((p5 - p1).norm(), 1e-3 * p1.norm());
}

// A landmark first seen at `depth` ahead (3 m is the default depth limit: 10 px of disparity
// against 1 px of noise), many times with fresh pixel noise, from a pose known exactly: the NEES
// of its initial estimate and its depth error over the depth's standard deviation, averaged.
struct InitialLandmarkError {
  double nees = 0.0;
  double depth_bias = 0.0;  // mean of (estimated - true depth) / its standard deviation
  double depth_error = 0.0;  // m, mean of estimated - true depth
};
InitialLandmarkError initial_landmark_error(bool unscented, double depth, int runs) {
  const CameraConfig camera;
  const StereoModel model(StereoModel::Space::kPixel, camera);
  const Eigen::Vector3d landmark(depth, 0.3, 1.2);
  const Eigen::LLT<Eigen::Matrix3d> pixel_noise(stereo_pixel_covariance(camera));
  JointEkfOptions options{Association::kKnown, 0.99, 0.9999, 1, 10, true};
  options.first_estimate_jacobians = true;
  options.unscented_landmark_init = unscented;
  Rng rng(20261225);
  InitialLandmarkError out;
  for (int run = 0; run < runs; ++run) {
    const StereoObservation o = stereo_observation(
        0, model.predict(Eigen::Vector3d::Zero(), landmark).h +
               pixel_noise.matrixL() * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()),
        camera);
    JointEkf<StereoModel> ekf(options, model);
    ekf.initialize({Pose2{0, 0, 0}});
    ekf.update(0, {o});
    const Eigen::Vector3d e = ekf.landmark(0) - landmark;
    const Eigen::Matrix3d p = ekf.landmark_covariance(0);
    out.nees += e.dot(p.ldlt().solve(e)) / runs;
    out.depth_bias += e.x() / std::sqrt(p(0, 0)) / runs;
    out.depth_error += e.x() / runs;
  }
  return out;
}

// The back-projection f b / d is convex in the disparity, and a landmark linearised at its noisy
// pixels gets its smallest depth variance where the disparity came out too large (the point too
// near): its normalised depth error is biased toward the robot (-0.08 / -0.11 / -0.18 standard
// deviations at 2 / 3 / 5 m) and its NEES above 3 (3.05 / 3.08 / 3.18). The unscented transform of
// the same pixels through the inverse model widens the depth where it is long and moves the mean
// out (by E[1/d] > 1/d: in metres it lies farther from the truth on average, 6 cm at 3 m against
// the linearised 3 cm, as the posterior mean of a skewed depth does): NEES 3.01 / 3.01 / 2.99,
// normalised bias -0.01 to -0.03. 20,000 runs: the NEES's standard error is 0.017, the bias's 0.007.
TEST(EkfSlam, UnscentedStartOfAFarLandmarkIsHonestWhereTheLinearisedOneIsNot) {
  constexpr int kRuns = 20000;
  for (const double depth : {2.0, 3.0, 5.0}) {
    const InitialLandmarkError linear = initial_landmark_error(false, depth, kRuns);
    const InitialLandmarkError unscented = initial_landmark_error(true, depth, kRuns);
    EXPECT_LT(linear.depth_bias, -0.06) << depth << " m";
    EXPECT_LT(std::abs(unscented.depth_bias), 0.04) << depth << " m";
    EXPECT_NEAR(unscented.nees, 3.0, 0.05) << depth << " m";
    EXPECT_GT(unscented.depth_error, linear.depth_error) << depth << " m";
    if (depth >= 3.0) EXPECT_GT(linear.nees, 3.06) << depth << " m";
  }
}

// A disparity of 1 px against 1 px of noise: the sigma point sqrt(3) sd below it has no depth, so
// the start is the linearised one, exactly (with the default 3 m limit no observation gets here).
TEST(EkfSlam, UnscentedStartFallsBackToTheLinearisedOneWhereASigmaPointHasNoDepth) {
  const CameraConfig camera;
  const StereoModel model(StereoModel::Space::kPixel, camera);
  StereoObservation o = stereo_observation(0, Eigen::Vector3d(150.0, 110.0, 1.0), camera);
  const auto start = [&](bool unscented) {
    JointEkfOptions options{Association::kKnown, 0.99, 0.9999, 1, 10, true};
    options.unscented_landmark_init = unscented;
    JointEkf<StereoModel> ekf(options, model);
    ekf.initialize({Pose2{1.0, 2.0, 0.3}});
    ekf.update(0, {o});
    return std::make_pair(Eigen::VectorXd(ekf.mean()), Eigen::MatrixXd(ekf.covariance()));
  };
  const auto [x_linear, p_linear] = start(false);
  const auto [x_unscented, p_unscented] = start(true);
  ASSERT_EQ(x_linear.size(), 6);
  EXPECT_EQ(x_unscented, x_linear);
  EXPECT_EQ(p_unscented, p_linear);
  // at 10 px the same call does move the mean: the branch above is the fallback, not a no-op
  o = stereo_observation(0, Eigen::Vector3d(150.0, 110.0, 10.0), camera);
  EXPECT_GT((start(true).first - start(false).first).norm(), 1e-3);
}

TEST(EkfSlam, CovarianceStaysSymmetricPositiveSemidefinite) {
  const LoopSim sim;
  // two robots on the same circle, half a turn apart, with nearest-neighbour association
  EkfConfig config;
  config.association = "nn";
  config.measurement_space = "point";  // the simulation below draws points, not pixels
  EkfSlam slam(config, sim.noise, CameraConfig{});
  std::vector<Pose2> truth = {{0, 0, 0}, apply_increment({0, 0, 0}, {0, 0, 0})};
  for (int k = 0; k < 31; ++k) truth[1] = apply_increment(truth[1], {0.05, 0.2, 0.05});
  slam.initialize(truth);
  Rng rng(7);
  for (int k = 0; k < 400; ++k) {
    SlamStepInput in;
    in.step = k;
    for (auto& t : truth) {
      const OdometryIncrement inc{0.05, 0.2, 0.05};
      t = apply_increment(t, inc);
      in.odometry.push_back(sample_odometry(inc, sim.noise, rng));
      in.observations.push_back(sim.observe(t, rng));
    }
    slam.step(in);
    if (k % 100 == 99) {
      const Eigen::MatrixXd p = slam.filter().covariance();
      EXPECT_EQ((p - p.transpose()).cwiseAbs().maxCoeff(), 0.0);
      // a pivoted LDL^T of a PSD matrix has no negative pivot
      EXPECT_GT(p.ldlt().vectorD().minCoeff(), -1e-12);
    }
  }
  // nearest neighbour found the 8 landmarks; a consistent filter starts a spurious one for about
  // 1e-4 of its ~5000 observations (the new-landmark gate), so allow one
  EXPECT_GE(slam.filter().landmarks(), 8);
  EXPECT_LE(slam.filter().landmarks(), 9);
  const auto& e = slam.estimate();
  for (const auto& l : e.landmarks) EXPECT_LT((l.position - sim.landmarks[l.true_id]).norm(), 0.3);
}

TEST(EkfSlam, TentativeLandmarksAreNotExported) {
  EkfConfig config;
  config.association = "known";
  config.confirm_after = 2;
  config.measurement_space = "point";  // hand-made points
  EkfSlam slam(config, OdometryConfig{}, CameraConfig{});
  slam.initialize({Pose2{0, 0, 0}});
  const Eigen::Matrix3d r = 0.01 * Eigen::Matrix3d::Identity();
  SlamStepInput in;
  in.odometry = {OdometryIncrement{}};
  in.observations = {{{3, {2.0, 0.0, 0.5}, r}, {4, {2.0, 1.0, 0.5}, r}}};
  slam.step(in);
  EXPECT_EQ(slam.last_step_stats().new_landmarks, 2);
  EXPECT_EQ(slam.filter().landmarks(), 2);
  EXPECT_TRUE(slam.estimate().landmarks.empty());
  in.observations = {{{4, {2.0, 1.0, 0.5}, r}}};
  slam.step(in);
  EXPECT_EQ(slam.last_step_stats().matched, 1);
  ASSERT_EQ(slam.estimate().landmarks.size(), 1u);
  EXPECT_EQ(slam.estimate().landmarks[0].true_id, 4);
}

TEST(EkfSlam, AmbiguousObservationsAreRejected) {
  JointEkf<StereoModel> ekf;
  ekf.initialize({Pose2{0, 0, 0}});
  const Eigen::Matrix3d r = 0.01 * Eigen::Matrix3d::Identity();
  ekf.update(0, {{0, {2.0, 0.0, 0.5}, r}});
  // D^2 = 0.25 / 0.02 = 12.5 on one axis: outside the 0.99 gate (11.34), inside the 0.9999 one (21.1)
  const EkfUpdateStats st = ekf.update(0, {{1, {2.5, 0.0, 0.5}, r}});
  EXPECT_EQ(st.rejected, 1);
  EXPECT_EQ(st.new_landmarks, 0);
  EXPECT_EQ(ekf.update(0, {{1, {2.8, 0.0, 0.5}, r}}).new_landmarks, 1);
}

TEST(EkfSlam, RegisteredFactoryTakesTheTrialConfig) {
  TrialConfig config;
  config.slam.backend = "ekf";
  config.slam.settings<EkfConfig>().association = "jcbb";
  const auto backend = ekf_registration().factory(config);
  EXPECT_EQ(backend->name(), "ekf");
  EXPECT_EQ(dynamic_cast<EkfSlam&>(*backend).filter().options().association, Association::kJcbb);
}

TEST(EkfSlam, NonFiniteInputFailsTheTrial) {
  EkfSlam slam(EkfConfig{}, OdometryConfig{}, CameraConfig{});
  slam.initialize({Pose2{0, 0, 0}});
  SlamStepInput in;
  in.step = 12;
  in.odometry = {OdometryIncrement{0.0, std::nan(""), 0.0}};
  in.observations = {{}};
  try {
    slam.step(in);
    FAIL() << "no TrialFailure";
  } catch (const TrialFailure& f) {
    EXPECT_EQ(f.step(), 12);
  }
}

}  // namespace
}  // namespace explora
