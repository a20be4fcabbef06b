// Configuration of the integrated strategy `integrated` (reference 2.6, MRXT tec6; Makarenko et
// al. 2002): score = U/Umax - lambda_I1 L/Lmax + lambda_I2 Loc(a), where Loc compares the pose
// covariance expected at the destination from the mapped landmarks in range with the current one.
#pragma once

#include "explora/validator.h"

namespace explora {

struct IntegratedConfig {
  double utility_weight = 1.0;       // weight of U/Umax; typically 1
  double cost_weight = 0.5;          // lambda_I1, weight of L/Lmax; typically 0.5
  double localisation_weight = 1.5;  // lambda_I2, weight of Loc; typically 1.5
  double utility_radius = 8.0;       // m, radius of the visible region whose unknown cells are U; typically 8
  double camera_range = 5.0;         // m, landmarks nearer the destination than this count for Loc; typically 5
  // m, isotropic measurement noise added to each landmark's innovation covariance; 0 = the
  // reference, which ignores R (pitfall c); typically 0
  double measurement_sigma = 0.0;
  // score units, a robot keeps the goal it last chose while that goal's score is within this of
  // the best; 0 = off (the reference); typically 0.5 where the covariance feedback shows
  double goal_hysteresis = 0.0;

  template <class V> void visit(V& v) {
    v.field("utility_weight", utility_weight, "1", "weight of the normalised visible-unknown utility");
    v.field("cost_weight", cost_weight, "1", "lambda_I1, weight of the normalised path cost");
    v.field("localisation_weight", localisation_weight, "1", "lambda_I2, weight of the localisability term");
    v.field("utility_radius", utility_radius, "m", "radius of the visible region counted by the utility");
    v.field("camera_range", camera_range, "m", "landmarks within this 2D distance of a destination count for Loc");
    v.field("measurement_sigma", measurement_sigma, "m",
            "isotropic noise added to each landmark's innovation covariance (0 = reference)");
    v.field("goal_hysteresis", goal_hysteresis, "1",
            "keep the goal last chosen while its score is within this of the best: the localisability term reads the robot's own covariance, which changes as it drives, and can make two goals take turns (0 = off, the reference)");
  }
  void validate(Validator& check) const;
};

}  // namespace explora
