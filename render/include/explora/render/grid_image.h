// Off-screen pictures of recorded occupancy grids, drawn with Cairo (no display needed).
// Reads only what the store returns: any recorded trial can be drawn later.
#pragma once

#include <string>

#include "explora/store.h"

namespace explora::render {

/// Colours of the three cell states, as 0xRRGGBB.
inline constexpr unsigned kFreeColour = 0xf4f4f4;
inline constexpr unsigned kOccupiedColour = 0x202020;
inline constexpr unsigned kUnknownColour = 0x9aa5b1;

/// Writes the grid as a PNG, pixels_per_cell pixels per cell, north up (grid row 0 at the bottom).
/// Throws std::runtime_error naming the file when Cairo cannot write it.
void write_grid_png(const StoredGrid& grid, const std::string& path, int pixels_per_cell = 2);

}  // namespace explora::render
