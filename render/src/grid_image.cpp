#include "explora/render/grid_image.h"

#include <cairo.h>

#include <cassert>
#include <memory>
#include <stdexcept>

namespace explora::render {

void write_grid_png(const StoredGrid& grid, const std::string& path, int pixels_per_cell) {
  assert(pixels_per_cell > 0);
  const GridGeometry& g = grid.geometry;
  const int w = g.width * pixels_per_cell, h = g.height * pixels_per_cell;
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h), cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(path + ": cannot create a " + std::to_string(w) + "x" + std::to_string(h) + " image");
  // write the pixels directly: one fill per cell would cost a path per cell
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int py = 0; py < h; ++py) {
    const int iy = g.height - 1 - py / pixels_per_cell;  // image row 0 is the top of the map
    auto* row = reinterpret_cast<std::uint32_t*>(data + py * stride);
    for (int px = 0; px < w; ++px) {
      const auto s = static_cast<CellState>(grid.states[g.index(px / pixels_per_cell, iy)]);
      row[px] = s == CellState::kFree ? kFreeColour : s == CellState::kOccupied ? kOccupiedColour : kUnknownColour;
    }
  }
  cairo_surface_mark_dirty(surface.get());
  const cairo_status_t status = cairo_surface_write_to_png(surface.get(), path.c_str());
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(path + ": cannot write PNG: " + cairo_status_to_string(status));
}

}  // namespace explora::render
