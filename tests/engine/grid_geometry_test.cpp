// Cell lookup of the raster shared by the truth and the estimated grid (explora/grid_geometry.h).
#include "explora/grid_geometry.h"

#include <gtest/gtest.h>

#include <utility>

namespace explora {
namespace {

TEST(GridGeometry, ClampedIndexAtIsIndexAtInsideAndTheNearestEdgeCellOutside) {
  const GridGeometry g{-1.0, 2.0, 0.1, 30, 20};  // x in [-1, 2), y in [2, 4)
  for (const auto& [x, y] : {std::pair{-0.95, 2.05}, std::pair{0.42, 3.17}, std::pair{1.99, 3.99}})
    EXPECT_EQ(g.clamped_index_at(x, y), g.index_at(x, y));
  EXPECT_EQ(g.index_at(-1.2, 3.0), -1);
  EXPECT_EQ(g.clamped_index_at(-1.2, 3.0), g.index(0, 10));
  EXPECT_EQ(g.clamped_index_at(5.0, 3.05), g.index(29, 10));
  EXPECT_EQ(g.clamped_index_at(0.05, -7.0), g.index(10, 0));
  EXPECT_EQ(g.clamped_index_at(9.0, 9.0), g.index(29, 19));
}

}  // namespace
}  // namespace explora
