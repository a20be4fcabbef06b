// Small hand-made worlds that several test files use (one definition, as the unity batches of a
// module's tests need).
#pragma once

#include <string>
#include <vector>

#include "explora/geometry.h"
#include "explora/scenario.h"

namespace explora::testing {

/// The four walls of the axis-aligned box [x0, x1] x [y0, y1].
inline std::vector<Segment> box_walls(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}}, {{x1, y0}, {x1, y1}}, {{x1, y1}, {x0, y1}}, {{x0, y1}, {x0, y0}}};
}

/// An empty walled box of w x h m, its bounds the walls.
inline Scenario box_scenario(double w, double h) {
  Scenario s;
  s.name = "box";
  s.bounds = {0.0, 0.0, w, h};
  s.walls = box_walls(0.0, 0.0, w, h);
  return s;
}

}  // namespace explora::testing
