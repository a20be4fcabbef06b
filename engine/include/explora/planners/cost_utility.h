// Configuration of the cost-utility strategy (reference 2.2): B(a) = w_U U(a) - lambda C(a), with
// U(a) the visible unknown area around a over pi r^2 and C(a) = L(a) / max L over the reachable
// frontier targets.
#pragma once

#include "explora/validator.h"

namespace explora {

struct CostUtilityConfig {
  double utility_weight = 1.0;  // 1, weight of U(a); typically 1
  double cost_weight = 0.5;     // 1, lambda_CU, weight of the normalised cost C(a); typically 0.5
  double utility_radius = 8.0;  // m, radius of the visible region U(a) counts; typically 8

  template <class V> void visit(V& v) {
    v.field("utility_weight", utility_weight, "1", "weight of the utility U (visible unknown area)");
    v.field("cost_weight", cost_weight, "1", "lambda: weight of the normalised path cost C");
    v.field("utility_radius", utility_radius, "m", "radius of the ray-cast region U counts");
  }
  void validate(Validator& check) const;
};

}  // namespace explora
