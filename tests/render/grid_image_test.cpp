#include "explora/render/grid_image.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <filesystem>

namespace explora::render {
namespace {

TEST(GridImage, PixelsShowTheCellStatesNorthUp) {
  StoredGrid grid;
  grid.geometry.width = 4;
  grid.geometry.height = 3;
  grid.states.assign(12, static_cast<std::uint8_t>(CellState::kUnknown));
  grid.states[grid.geometry.index(0, 0)] = static_cast<std::uint8_t>(CellState::kFree);      // bottom left
  grid.states[grid.geometry.index(3, 2)] = static_cast<std::uint8_t>(CellState::kOccupied);  // top right
  const auto path = std::filesystem::temp_directory_path() / ("explora_grid_" + std::to_string(::getpid()) + ".png");
  write_grid_png(grid, path.string(), 5);

  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), 20);
  EXPECT_EQ(cairo_image_surface_get_height(s), 15);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  auto pixel = [&](int x, int y) { return reinterpret_cast<const std::uint32_t*>(data + y * stride)[x] & 0xffffff; };
  EXPECT_EQ(pixel(2, 12), kFreeColour);      // bottom-left cell at the bottom of the image
  EXPECT_EQ(pixel(17, 2), kOccupiedColour);  // top-right cell at the top
  EXPECT_EQ(pixel(10, 7), kUnknownColour);
  cairo_surface_destroy(s);
  std::filesystem::remove(path);
}

TEST(GridImage, UnwritablePathIsAnError) {
  StoredGrid grid;
  grid.geometry.width = 2;
  grid.geometry.height = 2;
  grid.states.assign(4, 0);
  EXPECT_THROW(write_grid_png(grid, "/nonexistent-dir/x.png"), std::runtime_error);
}

}  // namespace
}  // namespace explora::render
