// The laser range finder that feeds the occupancy grid.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "explora/geometry.h"
#include "explora/rng.h"
#include "explora/validator.h"

namespace explora {

class World;

struct LaserConfig {
  int beams = 300;              // count; typically 300
  double angle_min_deg = -120;  // deg, first beam relative to the heading; typically -120
  double angle_max_deg = 120;   // deg, last beam; typically 120
  double range_min = 0.0;       // m, readings below are dropped; typically 0
  double range_max = 6.0;       // m, no echo beyond; typically 6
  double sigma = 0.1;           // relative noise, see noise_form; typically 0.1
  // "squared": range std-dev (sigma*range/3)^2, what the original tool computes (0.04 m at 6 m);
  // "linear": std-dev sigma*range/3 (0.2 m at 6 m), the formula its documentation states
  std::string noise_form = "squared";
  double offset_x = 0.0;        // m, sensor position in the robot frame; typically 0
  double offset_y = 0.0;        // m; typically 0

  template <class V> void visit(V& v) {
    v.field("beams", beams, "count", "beams per scan");
    v.field("angle_min_deg", angle_min_deg, "deg", "first beam angle relative to the heading");
    v.field("angle_max_deg", angle_max_deg, "deg", "last beam angle relative to the heading");
    v.field("range_min", range_min, "m", "shortest valid reading");
    v.field("range_max", range_max, "m", "longest reading (no echo beyond)");
    v.field("sigma", sigma, "1", "relative range noise (see noise_form)");
    v.field("noise_form", noise_form, "", "squared: std-dev (sigma*range/3)^2 (original tool); linear: sigma*range/3");
    v.field("offset_x", offset_x, "m", "sensor x in the robot frame");
    v.field("offset_y", offset_y, "m", "sensor y in the robot frame");
  }
  void validate(Validator& check) const;
  double angle(int beam) const;  ///< rad, beam angle relative to the robot heading
  /// Unit vector of `beam` in the world frame for a sensor heading of `heading` (rad).
  Eigen::Vector2d direction(int beam, double heading) const {
    const double a = heading + angle(beam);
    return {std::cos(a), std::sin(a)};
  }
};

/// One scan. ranges[i] is the measured range of beam i; a beam without echo holds range_max and
/// hit[i] == false (it clears space but marks no obstacle).
struct LaserScan {
  Pose2 sensor_pose;  // where the scan was taken (world frame, true or estimated)
  std::vector<float> ranges;
  std::vector<bool> hit;
  // the beams' unit vectors (cos, sin of heading + beam angle) at the heading they were computed
  // for (rad; NaN = none): the scan is integrated at the estimated pose, which with the true pose
  // has the same heading, and the sines and cosines of 300 beams are a tenth of a trial's time
  std::vector<Eigen::Vector2d> directions;
  double directions_heading = std::numeric_limits<double>::quiet_NaN();
  double directions_angle_min_deg = 0.0, directions_angle_max_deg = 0.0;  // of the config they were computed with

  /// Whether `directions` hold the beams of `config` at `heading` (rad).
  bool has_directions(const LaserConfig& config, double heading) const {
    return heading == directions_heading && directions.size() == static_cast<std::size_t>(config.beams) &&
           config.angle_min_deg == directions_angle_min_deg && config.angle_max_deg == directions_angle_max_deg;
  }
};

/// Simulates one scan from the robot's true pose: ray casting plus Gaussian range noise.
void simulate_laser(const World& world, const Pose2& robot_pose, const LaserConfig& config, Rng& rng,
                    LaserScan& scan);

}  // namespace explora
