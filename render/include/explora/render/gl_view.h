// The 3D view of one frame, rendered off-screen with legacy fixed-function OpenGL on Mesa's
// software rasteriser (no X server): OSMesa, or EGL surfaceless for Mesa builds without OSMesa.
#pragma once

#include <cairo.h>

#include <memory>
#include <string>

#include "explora/render/style.h"
#include "explora/render/trial_frames.h"

namespace explora::render {

enum class GlBackend { kOsmesa, kEgl };
/// "osmesa" or "egl"; throws InputError naming the value, and `source` (where the caller read it:
/// a flag, a function argument) as its location, otherwise.
GlBackend gl_backend_by_name(const std::string& name, const std::string& source = "gl");
const char* gl_backend_name(GlBackend backend);

struct GlCamera {
  enum class Mode { kOrbit, kFollow };
  Mode mode = Mode::kOrbit;
  double azimuth_deg = -70.0;   // orbit: direction from the centre to the camera, ccw from +x
  double elevation_deg = 50.0;  // orbit: above the floor
  double distance = 0.0;        // m, orbit: 0 fits the scenario
  int robot = 0;                // follow: behind this robot's true pose
  double fov_deg = 50.0;        // vertical field of view
};
/// "orbit" or "follow"; throws InputError naming the value otherwise.
GlCamera::Mode gl_camera_mode_by_name(const std::string& name, const std::string& source = "camera");

struct GlOptions {
  double wall_height = 2.0;        // m
  bool transparent_walls = false;  // walls at 45 % opacity
};

/// Colours of the 3D scene, as 0xRRGGBB, for tests and docs.
inline constexpr unsigned kGlSkyColour = 0xdde6ee;
inline constexpr unsigned kGlWallColour = 0xd9a066;  // lit faces; others darker by up to 35 %

class GlView {
 public:
  /// Makes a width x height off-screen context. Throws std::runtime_error saying why when the
  /// backend is not available here. trial must outlive the view. One view per thread.
  GlView(const TrialFrames& trial, int width, int height, GlBackend backend, Style style = default_style(),
         GlOptions options = {});
  ~GlView();
  GlView(const GlView&) = delete;
  GlView& operator=(const GlView&) = delete;

  /// Renders the frame; returns an ARGB32 image owned by the view, valid until the next call.
  cairo_surface_t* render_image(const Frame& frame, const GlCamera& camera);
  /// GL_RENDERER of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace explora::render
