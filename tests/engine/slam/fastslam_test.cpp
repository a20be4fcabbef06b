// The FastSLAM filter and the `pf` back end: in a linear-Gaussian setting (known heading, so the
// stereo model is linear in the position and the landmarks) the exact posterior is the EKF's,
// and the particle cloud must converge to it within its Monte Carlo error; maximum-likelihood
// association finds the known ids' map; the back end is a pure function of its seed.
#include "slam/fastslam.h"

#include <gtest/gtest.h>

#include <cmath>

#include "explora/config.h"
#include "explora/error.h"
#include "explora/rng.h"
#include "explora/trial.h"
#include "slam/joint_ekf.h"

namespace explora {
namespace {

struct Scene {
  std::vector<Eigen::Vector3d> landmarks;
  Pose2 truth{0.0, 0.0, 0.0};
  Rng rng{21};

  StereoObservation observe(int i, const Eigen::Matrix3d& r) {
    const Eigen::Vector3d d = landmarks[i] - Eigen::Vector3d(truth.x, truth.y, 0.0);
    const double c = std::cos(truth.theta), s = std::sin(truth.theta);
    StereoObservation o;
    o.landmark_id = i;
    const Eigen::LLT<Eigen::Matrix3d> llt(r);
    o.point = Eigen::Vector3d(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()) +
              llt.matrixL() * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    o.covariance = r;
    return o;
  }
};

// heading noise zero: rotations are exact, so the EKF is the Kalman filter of a linear system
OdometryConfig translation_noise_only() {
  OdometryConfig c;
  c.alpha1 = c.alpha2 = c.alpha4 = 0.0;
  c.alpha3 = 0.1;
  return c;
}

class LinearGaussian : public ::testing::TestWithParam<PfProposal> {};

TEST_P(LinearGaussian, CloudConvergesToTheKalmanPosterior) {
  constexpr int kParticles = 4000;
  const OdometryConfig noise = translation_noise_only();
  const Eigen::Matrix3d r = Eigen::Vector3d(0.04, 0.02, 0.01).asDiagonal();
  Scene scene;
  scene.landmarks = {{2, 1, 1}, {3, -1, 0.5}, {1, 2.5, 1.5}, {4, 0.5, 1}};
  JointEkfOptions eo;
  eo.association = Association::kKnown;
  JointEkf<StereoModel> ekf(eo);
  FastSlamOptions po;
  po.particles = kParticles;
  po.proposal = GetParam();
  po.association = PfAssociation::kKnown;
  FastSlam<StereoModel> pf(po, 7);
  ekf.initialize({scene.truth});
  pf.initialize({scene.truth});
  Rng odo(3);
  double least_ess = kParticles;
  for (int k = 0; k < 25; ++k) {
    // the heading stays 0 (rot1 + rot2 = 0) while the direction of travel turns: 2D uncertainty
    const double dir = 0.6 * std::sin(0.5 * k);
    const OdometryIncrement truth{dir, 0.3, -dir};
    const Pose2 moved = apply_increment(scene.truth, truth);
    scene.truth = moved;
    const OdometryIncrement reading = sample_odometry(truth, noise, odo);
    ekf.predict(0, reading, noise);
    pf.predict(0, reading, noise);
    std::vector<StereoObservation> obs;
    for (int i = 0; i < 4; ++i)
      if (k % 3 == i % 3 || k < 2) obs.push_back(scene.observe(i, r));
    ekf.update(0, obs);
    pf.update(0, obs);
    least_ess = std::min(least_ess, pf.effective_sample_size());
    pf.resample_if_needed();
  }
  ASSERT_TRUE(pf.health_problem().empty());
  const Eigen::Vector3d xe(ekf.pose(0).x, ekf.pose(0).y, ekf.pose(0).theta);
  const Eigen::Vector3d xp(pf.pose(0).x, pf.pose(0).y, pf.pose(0).theta);
  const Eigen::Matrix3d pe = ekf.pose_covariance(0), pp = pf.pose_covariance(0);
  EXPECT_NEAR(xp.z(), 0.0, 1e-12);  // no heading noise anywhere
  // Monte Carlo error of the mean: sd / sqrt(ESS) with ESS >= M / 2 between resamplings; the
  // resamplings add their own error, so 6 of those
  const double ess = 0.5 * kParticles;
  for (int a = 0; a < 2; ++a) {
    EXPECT_NEAR(xp[a], xe[a], 6.0 * std::sqrt(pe(a, a) / ess)) << "axis " << a;
    // the variance of the cloud within 20% (its own error is about sqrt(2 / ESS) = 3%)
    EXPECT_NEAR(pp(a, a), pe(a, a), 0.2 * pe(a, a)) << "axis " << a;
  }
  EXPECT_NEAR(pp(0, 1), pe(0, 1), 0.2 * std::sqrt(pe(0, 0) * pe(1, 1)));
  ASSERT_EQ(pf.landmarks(), 4);
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d m;
    Eigen::Matrix3d c;
    pf.landmark(i, m, c);
    const Eigen::Matrix3d ce = ekf.landmark_covariance(i);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(m[a], ekf.landmark(i)[a], 6.0 * std::sqrt(ce(a, a) / ess)) << "landmark " << i << " axis " << a;
      EXPECT_NEAR(c(a, a), ce(a, a), 0.2 * ce(a, a)) << "landmark " << i << " axis " << a;
    }
  }
  EXPECT_GT(least_ess, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Proposals, LinearGaussian, ::testing::Values(PfProposal::kFastSlam1, PfProposal::kFastSlam2),
                         [](const auto& info) { return info.param == PfProposal::kFastSlam1 ? "FastSlam1" : "FastSlam2"; });

TEST(FastSlam, InformedProposalKeepsMoreEffectiveParticles) {
  // sharp observations against a loose motion model: the odometry proposal wastes most particles
  OdometryConfig noise;
  noise.alpha3 = 0.3;
  const Eigen::Matrix3d r = 1e-4 * Eigen::Matrix3d::Identity();
  double ess[2];
  for (int v = 0; v < 2; ++v) {
    Scene scene;
    scene.landmarks = {{2, 1, 1}, {3, -1, 0.5}};
    FastSlamOptions po;
    po.particles = 500;
    po.proposal = v == 0 ? PfProposal::kFastSlam1 : PfProposal::kFastSlam2;
    po.association = PfAssociation::kKnown;
    FastSlam<StereoModel> pf(po, 9);
    pf.initialize({scene.truth});
    pf.update(0, {scene.observe(0, r), scene.observe(1, r)});
    pf.predict(0, {0.0, 0.5, 0.0}, noise);
    scene.truth = apply_increment(scene.truth, {0.0, 0.5, 0.0});
    pf.update(0, {scene.observe(0, r), scene.observe(1, r)});
    ess[v] = pf.effective_sample_size();
  }
  EXPECT_LT(ess[0], 0.2 * 500);
  EXPECT_GT(ess[1], 0.8 * 500);
}

TEST(FastSlam, MaximumLikelihoodFindsTheKnownMap) {
  // landmarks 2 m apart, observations 2 cm sharp: every sighting falls in exactly one gate
  const Eigen::Matrix3d r = 4e-4 * Eigen::Matrix3d::Identity();
  const OdometryConfig noise;
  Scene scene;
  for (int i = 0; i < 12; ++i) scene.landmarks.emplace_back(2.0 * (i % 4), 2.0 * (i / 4) - 2.0, 1.0);
  FastSlamOptions po;
  po.particles = 50;
  FastSlam<StereoModel> pf(po, 4);
  pf.initialize({scene.truth});
  for (int k = 0; k < 20; ++k) {
    const OdometryIncrement inc{0.05, 0.3, 0.0};
    pf.predict(0, inc, noise);
    scene.truth = apply_increment(scene.truth, inc);
    std::vector<StereoObservation> obs;
    for (int i = 0; i < 12; ++i)
      if ((i + k) % 2 == 0) obs.push_back(scene.observe(i, r));
    pf.update(0, obs);
    pf.resample_if_needed();
  }
  ASSERT_TRUE(pf.health_problem().empty());
  std::vector<LandmarkEstimate> est;
  pf.landmark_estimates(est);
  ASSERT_EQ(est.size(), 12u);
  std::vector<int> count(12, 0);
  for (const auto& l : est) {
    ASSERT_GE(l.true_id, 0);
    ++count[l.true_id];
    EXPECT_LT((l.position - scene.landmarks[l.true_id]).norm(), 0.2) << l.true_id;
  }
  for (int c : count) EXPECT_EQ(c, 1);
}

TEST(FastSlam, ResampledSiblingsShareMapBlocksUntilWritten) {
  FastSlamOptions po;
  po.particles = 100;
  po.proposal = PfProposal::kFastSlam1;  // the drawn poses differ, so the weights do
  po.association = PfAssociation::kKnown;
  po.resample_threshold = 1.0;  // resample whenever ESS < M
  FastSlam<StereoModel> pf(po, 2);
  Scene scene;
  for (int i = 0; i < 64; ++i) scene.landmarks.emplace_back(1.0 + 0.1 * i, 0.05 * i, 1.0);
  const Eigen::Matrix3d sharp = 1e-4 * Eigen::Matrix3d::Identity();
  pf.initialize({scene.truth});
  std::vector<StereoObservation> all;
  for (int i = 0; i < 64; ++i) all.push_back(scene.observe(i, sharp));
  pf.update(0, all);  // four blocks per particle
  const OdometryIncrement inc{0.0, 0.3, 0.0};
  pf.predict(0, inc, OdometryConfig{});
  scene.truth = apply_increment(scene.truth, inc);
  pf.update(0, {scene.observe(0, sharp), scene.observe(63, sharp)});
  ASSERT_TRUE(pf.resample_if_needed());
  const std::vector<int> parents = pf.last_parents();
  int siblings = 0;
  for (int p = 1; p < pf.particles(); ++p) {
    if (parents[p] != parents[p - 1]) continue;
    ++siblings;
    for (int b = 0; b < 4; ++b) EXPECT_TRUE(pf.map(p).shares_block(pf.map(p - 1), b)) << p << " block " << b;
  }
  ASSERT_GT(siblings, 0);
  // a write to landmark 0 clones block 0 in every particle and nothing else
  pf.predict(0, inc, OdometryConfig{});
  scene.truth = apply_increment(scene.truth, inc);
  pf.update(0, {scene.observe(0, sharp)});
  for (int p = 1; p < pf.particles(); ++p) {
    if (parents[p] != parents[p - 1]) continue;
    EXPECT_FALSE(pf.map(p).shares_block(pf.map(p - 1), 0)) << p;
    for (int b = 1; b < 4; ++b) EXPECT_TRUE(pf.map(p).shares_block(pf.map(p - 1), b)) << p << " block " << b;
    // each sibling updated its own copy from its own pose
    EXPECT_NE(pf.map(p)[0].mean, pf.map(p - 1)[0].mean) << p;
    EXPECT_EQ(pf.map(p)[5].mean, pf.map(p - 1)[5].mean) << p;
  }
  const std::size_t deep = static_cast<std::size_t>(pf.particles()) * 4 * sizeof(ParticleMap<3>::Block);
  EXPECT_LT(pf.memory_bytes(), deep);
}

TEST(PfSlam, PureFunctionOfTheSeed) {
  const Scenario scenario = load_scenario("small");
  auto run = [&](std::uint64_t seed) {
    TrialConfig c;
    c.robots = 2;
    c.seed = seed;
    c.slam.backend = "pf";
    c.slam.settings<PfConfig>().particles = 30;
    c.simulation.max_steps = 120;
    return run_trial(scenario, c);
  };
  const TrialResult a = run(5), b = run(5), d = run(6);
  ASSERT_EQ(a.status, "finished") << a.reason;
  EXPECT_EQ(a.metrics.ate_rms_m, b.metrics.ate_rms_m);
  EXPECT_EQ(a.metrics.map_error_rms_m, b.metrics.map_error_rms_m);
  EXPECT_EQ(a.metrics.nees_mean, b.metrics.nees_mean);
  EXPECT_NE(a.metrics.ate_rms_m, d.metrics.ate_rms_m);
}

TEST(PfSlam, ConfigurationIsValidated) {
  TrialConfig c;
  c.slam.backend = "pf";
  EXPECT_NO_THROW(validate_config(c));
  c.slam.settings<PfConfig>().proposal = "fastslam3";
  EXPECT_THROW(validate_config(c), InputError);
  c.slam.settings<PfConfig>().proposal = "fastslam1";
  c.slam.settings<PfConfig>().particles = 0;
  EXPECT_THROW(validate_config(c), InputError);
  c.slam.settings<PfConfig>().particles = 10;
  c.slam.settings<PfConfig>().estimate = "median";
  EXPECT_THROW(validate_config(c), InputError);
  c.slam.settings<PfConfig>().estimate = "best";
  c.slam.settings<PfConfig>().new_landmark_quantile = 0.5;  // below the gate
  EXPECT_THROW(validate_config(c), InputError);
}

}  // namespace
}  // namespace explora
