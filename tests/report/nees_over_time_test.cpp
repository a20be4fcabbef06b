// The pose NEES of a group over time from hand-made trials: which steps count at each time, how
// a trial that has ended leaves the mean, and the band of the count averaged.
#include "explora/report/nees_over_time.h"

#include <gtest/gtest.h>

#include <cmath>

#include "explora/report/chi_square.h"

namespace explora::report {
namespace {

// a trial with a team step every `dt` s from dt to `end`, each robot's NEES `per_robot`
TrialRow trial(double dt, double end, int robots, double per_robot) {
  TrialRow t;
  for (double time = dt; time <= end + 1e-9; time += dt) t.nees_steps.push_back({time, per_robot * robots, robots});
  return t;
}

TEST(NeesOverTime, MeansTheRobotsStillRunningWithTheirBand) {
  Dataset data;
  data.trials = {trial(0.5, 60, 2, 4.0), trial(0.5, 30, 1, 1.0)};  // the second ends halfway
  const NeesOverTime n = nees_over_time(data, {0, 1});
  // t = 0 lies before every first step: left out; then one point per common time up to 60 s
  ASSERT_EQ(n.time_s.size(), static_cast<std::size_t>(kNeesPoints));
  EXPECT_DOUBLE_EQ(n.time_s.front(), 60.0 / kNeesPoints);
  EXPECT_DOUBLE_EQ(n.time_s.back(), 60.0);
  for (std::size_t k = 0; k < n.time_s.size(); ++k) {
    const bool both = n.time_s[k] <= 30.0;
    EXPECT_EQ(n.count[k], both ? 3 : 2) << n.time_s[k];
    EXPECT_DOUBLE_EQ(n.mean[k], both ? (2 * 4.0 + 1.0) / 3 : 4.0) << n.time_s[k];
    const Interval band = nees_band(n.count[k]);
    EXPECT_DOUBLE_EQ(n.low[k], band.low);
    EXPECT_DOUBLE_EQ(n.high[k], band.high);
  }
}

TEST(NeesOverTime, TakesTheLatestStepAtOrBeforeEachTime) {
  Dataset data;
  TrialRow t;
  t.nees_steps = {{1.0, 3.0, 1}, {2.0, 30.0, 1}, {3.0, 300.0, 1}, {60.0, 6.0, 1}};
  data.trials = {t};
  const NeesOverTime n = nees_over_time(data, {0});
  for (std::size_t k = 0; k < n.time_s.size(); ++k) {
    const double time = n.time_s[k];
    const double expected = time < 2 ? 3.0 : time < 3 ? 30.0 : time < 60 ? 300.0 : 6.0;
    EXPECT_DOUBLE_EQ(n.mean[k], expected) << time;
  }
}

TEST(NeesOverTime, EmptyWithoutNees) {
  Dataset data;
  data.trials = {TrialRow{}, TrialRow{}};  // SLAM none: no step has a NEES
  EXPECT_TRUE(nees_over_time(data, {0, 1}).empty());
  EXPECT_TRUE(nees_over_time(data, {}).empty());
}

}  // namespace
}  // namespace explora::report
