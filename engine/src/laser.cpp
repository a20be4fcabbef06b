// The laser range finder: ray casting against the truth walls plus Gaussian range noise.
#include "explora/laser.h"

#include <algorithm>
#include <cmath>

#include "explora/world.h"

namespace explora {

void LaserConfig::validate(Validator& check) const {
  check.ge("beams", beams, 1);
  check.ge("angle_max_deg", angle_max_deg, angle_min_deg);
  check.in_range("angle_min_deg", angle_min_deg, -360.0, 360.0);
  check.in_range("angle_max_deg", angle_max_deg, -360.0, 360.0);
  check.ge("range_min", range_min, 0.0);
  check.gt("range_max", range_max, range_min);
  check.ge("sigma", sigma, 0.0);
  check.one_of("noise_form", noise_form, {"squared", "linear"});
}

double LaserConfig::angle(int beam) const {
  const double lo = angle_min_deg * kPi / 180.0;
  if (beams <= 1) return lo;
  const double hi = angle_max_deg * kPi / 180.0;
  return lo + (hi - lo) * static_cast<double>(beam) / static_cast<double>(beams - 1);
}

void simulate_laser(const World& world, const Pose2& robot_pose, const LaserConfig& config, Rng& rng,
                    LaserScan& scan) {
  const Eigen::Vector2d origin = robot_pose.transform({config.offset_x, config.offset_y});
  scan.sensor_pose = {origin.x(), origin.y(), robot_pose.theta};
  scan.ranges.resize(config.beams);
  scan.hit.resize(config.beams);
  scan.directions.resize(static_cast<std::size_t>(config.beams));
  scan.directions_heading = robot_pose.theta;
  scan.directions_angle_min_deg = config.angle_min_deg;
  scan.directions_angle_max_deg = config.angle_max_deg;
  const bool linear = config.noise_form == "linear";
  for (int i = 0; i < config.beams; ++i) {
    const Eigen::Vector2d dir = config.direction(i, robot_pose.theta);
    scan.directions[static_cast<std::size_t>(i)] = dir;
    const double d = world.cast_ray_along(origin, dir, config.range_max);
    if (d >= config.range_max) {
      scan.ranges[i] = static_cast<float>(config.range_max);
      scan.hit[i] = false;
    } else if (d < config.range_min) {
      // too close to measure: no obstacle is marked
      scan.ranges[i] = static_cast<float>(config.range_min);
      scan.hit[i] = false;
    } else {
      const double relative = config.sigma * d / 3.0;
      const double stddev = linear ? relative : relative * relative;
      const double noisy = d + rng.normal() * stddev;
      scan.ranges[i] = static_cast<float>(std::clamp(noisy, config.range_min, config.range_max));
      scan.hit[i] = true;
    }
  }
}

}  // namespace explora
