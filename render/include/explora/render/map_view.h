// The 2D map picture of one frame, drawn with Cairo onto any surface: the same drawing code
// makes PNG, SVG and PDF files and the 2D video frames.
#pragma once

#include <cairo.h>

#include <Eigen/Core>
#include <string>

#include "explora/render/style.h"
#include "explora/render/trial_frames.h"

namespace explora::render {

struct MapOptions {
  bool laser_rays = false;   // recomputed from the true pose and the true walls
  bool legend = true;        // side panel: legend, scale bar, time, explored fraction, map error
  bool trajectories = true;  // true (solid) and estimated (dashed) paths so far
};

enum class ImageFormat { kPng, kSvg, kPdf };
/// "png", "svg" or "pdf"; throws InputError naming the value otherwise.
ImageFormat image_format_by_name(const std::string& name, const std::string& source = "format");
const char* extension(ImageFormat format);  ///< without the dot

class MapView {
 public:
  /// trial must outlive the view.
  MapView(const TrialFrames& trial, Style style, MapOptions options = {});
  ~MapView();
  MapView(const MapView&) = delete;
  MapView& operator=(const MapView&) = delete;

  const Style& style() const { return style_; }
  /// Draws the frame over the rectangle (0, 0, width, height) of cr's user space.
  void draw(cairo_t* cr, const Frame& frame, int width, int height);
  /// Where a world point (m) lands in a width x height picture (px, origin top left).
  Eigen::Vector2d to_device(const Eigen::Vector2d& world, int width, int height) const;
  /// Draws into an ARGB32 image owned by the view (reused from frame to frame while the size
  /// stays) and returns it; valid until the next call.
  cairo_surface_t* render_image(const Frame& frame, int width, int height);
  /// Writes one picture. Throws std::runtime_error naming the file when Cairo cannot write it.
  void write(const Frame& frame, ImageFormat format, const std::string& path, int width, int height);

 private:
  struct Layout;
  Layout layout(int width, int height) const;
  void draw_static(cairo_t* cr, const Layout& l);
  void draw_grid(cairo_t* cr, const Layout& l, const Frame& frame);
  void draw_panel(cairo_t* cr, const Layout& l, const Frame& frame);

  const TrialFrames& trial_;
  Style style_;
  MapOptions options_;
  Bounds view_;  // world rectangle shown
  // caches: the grid snapshot as one cell-per-pixel image, the static layer (walls, true
  // landmarks) for raster targets, the frame image
  const StoredGrid* grid_key_ = nullptr;
  cairo_surface_t* grid_image_ = nullptr;
  cairo_surface_t* static_layer_ = nullptr;
  cairo_surface_t* frame_image_ = nullptr;
};

}  // namespace explora::render
