// Appearance-based association in whole trials (issue 16, item 2): the association counts each
// step records, the precision and recall they give, the look-alike model, and a full map.
#include <gtest/gtest.h>

#include <filesystem>

#include "explora/slam/ekf.h"
#include "explora/store.h"
#include "explora/trial.h"
#include "support/files.h"

namespace explora {
namespace {

using testing::temp_db;

namespace fs = std::filesystem;

TrialConfig ekf(int robots) {
  TrialConfig c;
  c.robots = robots;
  c.seed = 2;
  c.slam.backend = "ekf";
  return c;
}

struct Recorded {
  TrialResult result;
  std::vector<StoredTeamStep> steps;
  std::vector<StoredEvent> events;
};

Recorded run_recorded(const TrialConfig& c, const std::string& name) {
  const Scenario scenario = load_scenario("small");
  auto store = Store::open(temp_db(name).string(), OpenMode::kReadWrite);
  Trial trial(scenario, c);
  Recorded out;
  {
    auto recorder = store->make_recorder();
    out.result = trial.run(recorder.get());
  }
  out.steps = store->team_steps(trial.info().trial_id);
  out.events = store->events(trial.info().trial_id);
  return out;
}

TEST(Association, DefaultIsTheOriginalToolsDescriptorMatchAndItIsRight) {
  const TrialConfig c = ekf(1);
  ASSERT_EQ(c.slam.settings<EkfConfig>().association, "appearance");
  ASSERT_EQ(c.appearance.descriptors, "index");
  const Recorded r = run_recorded(c, "default.db");
  ASSERT_EQ(r.result.status, "finished") << r.result.reason;
  const TrialMetrics& m = r.result.metrics;
  // distinct descriptors 1 apart and a 0.5 threshold: no false match can pass
  EXPECT_GT(m.association_true, 200);
  EXPECT_EQ(m.association_false, 0);
  EXPECT_EQ(m.association_precision, 1.0);
  // the chi-square gate (0.99) turns a few true matches away; a consistent filter keeps them rare
  EXPECT_GT(m.association_recall, 0.95);
  // the counts of the steps add up to the trial's, and to the matches the back end reports
  long t = 0, f = 0, missed = 0, matched = 0;
  for (const StoredTeamStep& s : r.steps) {
    t += s.record.slam.true_matches;
    f += s.record.slam.false_matches;
    missed += s.record.slam.missed_matches;
    matched += s.record.slam.matched;
  }
  EXPECT_EQ(t, m.association_true);
  EXPECT_EQ(f, m.association_false);
  EXPECT_EQ(missed, m.association_missed);
  EXPECT_EQ(matched, t + f);
  EXPECT_NEAR(m.association_recall, static_cast<double>(t) / static_cast<double>(t + missed), 1e-12);
}

TEST(Association, NoisyDescriptorsMakeFalseMatchesThatTheMetricsCount) {
  TrialConfig c = ekf(1);
  // neighbouring landmarks have neighbouring ids: with noise 0.6 a descriptor is often nearer a
  // neighbour's, and the nearest descriptor inside the gate wins. The pixel-space gate is tight
  // (1.27 m between landmarks is 100 px at 4 m), so the odometry is made poor enough for
  // neighbours to share a gate
  c.appearance.noise = 0.6;
  c.slam.settings<EkfConfig>().descriptor_threshold = 1.5;
  c.odometry.alpha1 = c.odometry.alpha2 = 0.3;
  const Recorded r = run_recorded(c, "noisy.db");
  ASSERT_EQ(r.result.status, "finished") << r.result.reason;
  const TrialMetrics& m = r.result.metrics;
  EXPECT_GT(m.association_false, 0);
  EXPECT_LT(m.association_precision, 1.0);
  EXPECT_NEAR(m.association_precision,
              static_cast<double>(m.association_true) / static_cast<double>(m.association_true + m.association_false),
              1e-12);
}

TEST(Association, WithoutNoiseTheSamePoorOdometryMakesNoFalseMatch) {
  TrialConfig c = ekf(1);
  c.odometry.alpha1 = c.odometry.alpha2 = 0.3;
  const Recorded r = run_recorded(c, "poor_odometry.db");
  EXPECT_EQ(r.result.metrics.association_false, 0);
  // where geometry alone decides (nn), it is wrong often
  c.slam.settings<EkfConfig>().association = "nn";
  const Recorded nn = run_recorded(c, "poor_odometry_nn.db");
  EXPECT_GT(nn.result.metrics.association_false, 10);
}

TEST(Association, KnownIdsAreNeverWrong) {
  TrialConfig c = ekf(1);
  c.slam.settings<EkfConfig>().association = "known";
  const Recorded r = run_recorded(c, "known.db");
  EXPECT_EQ(r.result.metrics.association_false, 0);
  EXPECT_EQ(r.result.metrics.association_duplicates, 0);
}

TEST(Association, AFullMapIsAnEventAndACount) {
  TrialConfig c = ekf(1);
  c.slam.settings<EkfConfig>().max_landmarks = 10;
  const Recorded r = run_recorded(c, "full.db");
  ASSERT_EQ(r.result.status, "finished") << r.result.reason;
  EXPECT_EQ(r.result.metrics.landmarks_mapped, 10);
  EXPECT_GT(r.result.metrics.landmarks_rejected_full, 0);
  int full_events = 0;
  for (const StoredEvent& e : r.events) full_events += e.type == "MAP_FULL";
  EXPECT_EQ(full_events, 1);  // said once, on the first refusal
  long rejected = 0;
  for (const StoredTeamStep& s : r.steps) rejected += s.record.slam.capacity_rejected;
  EXPECT_EQ(rejected, r.result.metrics.landmarks_rejected_full);
}

}  // namespace
}  // namespace explora
