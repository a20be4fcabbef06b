#include "explora/render/map_view.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "explora/error.h"

namespace explora::render {

ImageFormat image_format_by_name(const std::string& name, const std::string& source) {
  if (name == "png") return ImageFormat::kPng;
  if (name == "svg") return ImageFormat::kSvg;
  if (name == "pdf") return ImageFormat::kPdf;
  throw InputError({source, 0, 0}, "format", name, "must be png, svg or pdf");
}

const char* extension(ImageFormat format) {
  switch (format) {
    case ImageFormat::kPng: return "png";
    case ImageFormat::kSvg: return "svg";
    case ImageFormat::kPdf: return "pdf";
  }
  return "png";
}

struct MapView::Layout {
  int width = 0, height = 0;
  double scale = 1.0;     // style sizes are for 720 px high pictures
  double font = 13.0;     // px
  double panel_x = 0.0;   // left edge of the side panel (== width without one)
  double ppm = 1.0;       // px per metre
  double ox = 0.0, oy = 0.0;  // device position of the view's (xmin, ymax) corner
  cairo_matrix_t world;   // world metres -> device px (y up -> y down)

  Eigen::Vector2d device(double x, double y, const Bounds& v) const {
    return {ox + (x - v.xmin) * ppm, oy + (v.ymax - y) * ppm};
  }
};

namespace {

void set_colour(cairo_t* cr, const Rgb& c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

std::uint32_t argb(const Rgb& c) {
  auto byte = [](double v) { return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  return 0xff000000u | byte(c.r) << 16 | byte(c.g) << 8 | byte(c.b);
}

// strokes the current path with a width in device px whatever the transform the path was built in
void stroke_px(cairo_t* cr, double width_px, bool dashed = false, double dash_px = 6.0) {
  cairo_save(cr);
  cairo_identity_matrix(cr);
  cairo_set_line_width(cr, width_px);
  if (dashed) {
    const double d[] = {dash_px, dash_px * 0.7};
    cairo_set_dash(cr, d, 2, 0.0);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void polyline(cairo_t* cr, const std::vector<Eigen::Vector2d>& pts, int n) {
  n = std::min<int>(n, static_cast<int>(pts.size()));
  for (int i = 0; i < n; ++i) {
    if (i == 0) cairo_move_to(cr, pts[i].x(), pts[i].y());
    else cairo_line_to(cr, pts[i].x(), pts[i].y());
  }
}

// the 3-sigma ellipse of a 2x2 covariance as a path (world coordinates); false when degenerate
bool ellipse_path(cairo_t* cr, const Eigen::Vector2d& centre, const Eigen::Matrix2d& cov) {
  if (!cov.allFinite()) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (cov + cov.transpose()));
  const Eigen::Vector2d l = eig.eigenvalues().cwiseMax(0.0);
  if (l.maxCoeff() < 1e-12) return false;
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  cairo_save(cr);
  cairo_translate(cr, centre.x(), centre.y());
  cairo_rotate(cr, std::atan2(major.y(), major.x()));
  cairo_scale(cr, std::max(3.0 * std::sqrt(l(1)), 1e-4), std::max(3.0 * std::sqrt(l(0)), 1e-4));
  cairo_new_sub_path(cr);
  cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * kPi);
  cairo_restore(cr);
  return true;
}

void footprint_path(cairo_t* cr, const Pose2& pose, const std::vector<Eigen::Vector2d>& footprint) {
  for (std::size_t i = 0; i < footprint.size(); ++i) {
    const Eigen::Vector2d p = pose.transform(footprint[i]);
    if (i == 0) cairo_move_to(cr, p.x(), p.y());
    else cairo_line_to(cr, p.x(), p.y());
  }
  cairo_close_path(cr);
}

// a length of 1, 2 or 5 times a power of ten close to `target` metres
double nice_length(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(std::max(target, 1e-6))));
  for (const double m : {5.0, 2.0, 1.0})
    if (m * p <= target) return m * p;
  return p;
}

void set_font(cairo_t* cr, const Style& style, double size, bool bold = false) {
  cairo_select_font_face(cr, style.font.c_str(), CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  // no hinting: the same glyph shapes on every machine and in every format
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
}

}  // namespace

MapView::MapView(const TrialFrames& trial, Style style, MapOptions options)
    : trial_(trial), style_(std::move(style)), options_(options) {
  if (style_.robots.empty()) style_.robots = default_style().robots;
  const Bounds& b = trial_.scenario().bounds;
  const double margin = 0.03 * std::max(b.width(), b.height());
  view_ = {b.xmin - margin, b.ymin - margin, b.xmax + margin, b.ymax + margin};
}

MapView::~MapView() {
  for (cairo_surface_t* s : {grid_image_, static_layer_, frame_image_})
    if (s) cairo_surface_destroy(s);
}

MapView::Layout MapView::layout(int width, int height) const {
  Layout l;
  l.width = width;
  l.height = height;
  l.scale = std::max(height, 1) / 720.0;
  l.font = style_.font_size * l.scale;
  const double panel = options_.legend ? std::min(l.font * 15.0, 0.45 * width) : 0.0;
  l.panel_x = width - panel;
  const double pad = 0.02 * std::min(width, height);
  const double aw = std::max(l.panel_x - 2 * pad, 1.0), ah = std::max(height - 2 * pad, 1.0);
  l.ppm = std::min(aw / view_.width(), ah / view_.height());
  l.ox = pad + 0.5 * (aw - l.ppm * view_.width());
  l.oy = pad + 0.5 * (ah - l.ppm * view_.height());
  cairo_matrix_init(&l.world, l.ppm, 0.0, 0.0, -l.ppm, l.ox - view_.xmin * l.ppm, l.oy + view_.ymax * l.ppm);
  return l;
}

Eigen::Vector2d MapView::to_device(const Eigen::Vector2d& world, int width, int height) const {
  return layout(width, height).device(world.x(), world.y(), view_);
}

void MapView::draw_grid(cairo_t* cr, const Layout& l, const Frame& frame) {
  // the whole view starts unknown; the snapshot covers its own raster
  cairo_save(cr);
  cairo_transform(cr, &l.world);
  cairo_rectangle(cr, view_.xmin, view_.ymin, view_.width(), view_.height());
  cairo_restore(cr);
  set_colour(cr, style_.unknown);
  cairo_fill(cr);
  if (!frame.grid) return;
  const GridGeometry& g = frame.grid->geometry;
  if (static_cast<int>(frame.grid->states.size()) != g.size() || g.size() == 0) return;
  if (grid_key_ != frame.grid || !grid_image_) {
    if (grid_image_) cairo_surface_destroy(grid_image_);
    grid_image_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, g.width, g.height);
    cairo_surface_flush(grid_image_);
    unsigned char* data = cairo_image_surface_get_data(grid_image_);
    const int stride = cairo_image_surface_get_stride(grid_image_);
    const std::uint32_t colours[3] = {argb(style_.unknown), argb(style_.free), argb(style_.occupied)};
    for (int iy = 0; iy < g.height; ++iy) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + (g.height - 1 - iy) * stride);  // north up
      const std::uint8_t* s = frame.grid->states.data() + static_cast<std::size_t>(iy) * g.width;
      for (int ix = 0; ix < g.width; ++ix) row[ix] = colours[std::min<int>(s[ix], 2)];
    }
    if (frame.frontier_cells) {
      const std::uint32_t fc = argb(style_.frontier);
      for (const int c : *frame.frontier_cells)
        reinterpret_cast<std::uint32_t*>(data + (g.height - 1 - g.cell_y(c)) * stride)[g.cell_x(c)] = fc;
    }
    cairo_surface_mark_dirty(grid_image_);
    grid_key_ = frame.grid;
  }
  // one scaled image, nearest-neighbour: sharp cells at the cost of one blit
  cairo_save(cr);
  const Eigen::Vector2d top_left = l.device(g.origin_x, g.origin_y + g.height * g.resolution, view_);
  cairo_translate(cr, top_left.x(), top_left.y());
  cairo_scale(cr, l.ppm * g.resolution, l.ppm * g.resolution);
  cairo_set_source_surface(cr, grid_image_, 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0.0, 0.0, g.width, g.height);
  cairo_fill(cr);
  cairo_restore(cr);
}

void MapView::draw_static(cairo_t* cr, const Layout& l) {
  const Scenario& sc = trial_.scenario();
  cairo_save(cr);
  cairo_transform(cr, &l.world);
  for (const auto& poly : sc.polygons) {
    polyline(cr, poly, static_cast<int>(poly.size()));
    cairo_close_path(cr);
  }
  cairo_restore(cr);
  set_colour(cr, style_.wall, 0.35);
  cairo_fill(cr);
  cairo_save(cr);
  cairo_transform(cr, &l.world);
  for (const Segment& s : sc.all_segments()) {
    cairo_move_to(cr, s.a.x(), s.a.y());
    cairo_line_to(cr, s.b.x(), s.b.y());
  }
  cairo_restore(cr);
  set_colour(cr, style_.wall);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  stroke_px(cr, style_.wall_width * l.scale);
  const double r = style_.marker_size * l.scale;
  for (const Landmark& m : sc.landmarks) {
    const Eigen::Vector2d p = l.device(m.position.x(), m.position.y(), view_);
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x(), p.y(), r, 0.0, 2.0 * kPi);
  }
  set_colour(cr, style_.true_landmark);
  cairo_fill(cr);
}

void MapView::draw(cairo_t* cr, const Frame& frame, int width, int height) {
  const Layout l = layout(width, height);
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, width, height);
  cairo_clip(cr);
  set_colour(cr, style_.background);
  cairo_paint(cr);
  // map content stays inside the map area, clear of the panel
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, l.panel_x, height);
  cairo_clip(cr);
  draw_grid(cr, l, frame);

  // static layer: cached for raster targets, drawn directly into vector ones
  cairo_surface_t* target = cairo_get_target(cr);
  if (cairo_surface_get_type(target) == CAIRO_SURFACE_TYPE_IMAGE) {
    if (!static_layer_ || cairo_image_surface_get_width(static_layer_) != width ||
        cairo_image_surface_get_height(static_layer_) != height) {
      if (static_layer_) cairo_surface_destroy(static_layer_);
      static_layer_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
      cairo_t* sc = cairo_create(static_layer_);
      draw_static(sc, l);
      cairo_destroy(sc);
    }
    cairo_set_source_surface(cr, static_layer_, 0.0, 0.0);
    cairo_paint(cr);
  } else {
    draw_static(cr, l);
  }

  const TrialConfig& cfg = trial_.config();
  const std::vector<Eigen::Vector2d> footprint = cfg.robot.footprint_points();
  const double lw = style_.line_width * l.scale;
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);

  if (options_.laser_rays) {
    const LaserConfig& laser = cfg.laser;
    const int every = std::max(1, laser.beams / 90);
    for (const RobotFrame& rf : frame.robots) {
      const Pose2& p = rf.record.true_pose;
      const Eigen::Vector2d o = p.transform({laser.offset_x, laser.offset_y});
      cairo_save(cr);
      cairo_transform(cr, &l.world);
      for (int b = 0; b < laser.beams; b += every) {
        const double a = p.theta + laser.angle(b);
        const double d = trial_.world().cast_ray(o, a, laser.range_max);
        cairo_move_to(cr, o.x(), o.y());
        cairo_line_to(cr, o.x() + d * std::cos(a), o.y() + d * std::sin(a));
      }
      cairo_restore(cr);
      set_colour(cr, style_.laser, 0.7);
      stroke_px(cr, std::max(1.0, 0.5 * lw));
    }
  }

  // camera field of view: the horizontal opening of the image out to range_max
  const CameraConfig& cam = cfg.camera;
  const double half_fov = std::atan2(0.5 * cam.width_px, cam.focal_px);
  for (const RobotFrame& rf : frame.robots) {
    const Pose2& p = rf.record.true_pose;
    const Eigen::Vector2d c = p.transform({cam.offset_x, cam.offset_y});
    cairo_save(cr);
    cairo_transform(cr, &l.world);
    // the part of the opening the walls leave visible: a fan of rays
    constexpr int kRays = 32;
    cairo_move_to(cr, c.x(), c.y());
    for (int i = 0; i <= kRays; ++i) {
      const double a = p.theta - half_fov + 2.0 * half_fov * i / kRays;
      const double d = trial_.world().cast_ray(c, a, cam.range_max);
      cairo_line_to(cr, c.x() + d * std::cos(a), c.y() + d * std::sin(a));
    }
    cairo_close_path(cr);
    cairo_restore(cr);
    set_colour(cr, style_.robot_colour(rf.robot), style_.fov_alpha);
    cairo_fill(cr);
  }

  if (options_.trajectories) {
    for (const RobotFrame& rf : frame.robots) {
      const Rgb& colour = style_.robot_colour(rf.robot);
      cairo_save(cr);
      cairo_transform(cr, &l.world);
      polyline(cr, trial_.true_path(rf.robot), rf.trajectory_length);
      cairo_restore(cr);
      set_colour(cr, colour, 0.9);
      stroke_px(cr, lw);
      cairo_save(cr);
      cairo_transform(cr, &l.world);
      polyline(cr, trial_.estimated_path(rf.robot), rf.trajectory_length);
      cairo_restore(cr);
      set_colour(cr, colour, 0.9);
      stroke_px(cr, lw, true, 5.0 * l.scale);
    }
  }

  // current targets and the planned paths to them
  for (const RobotFrame& rf : frame.robots) {
    if (!rf.record.has_goal) continue;
    const Rgb& colour = style_.robot_colour(rf.robot);
    if (rf.plan && !rf.plan->path.empty()) {
      cairo_save(cr);
      cairo_transform(cr, &l.world);
      polyline(cr, rf.plan->path, static_cast<int>(rf.plan->path.size()));
      cairo_restore(cr);
      set_colour(cr, colour, 0.8);
      stroke_px(cr, lw, true, 1.5 * l.scale);
    }
    const Eigen::Vector2d g = l.device(rf.record.goal.x(), rf.record.goal.y(), view_);
    const double s = 6.0 * l.scale;
    cairo_move_to(cr, g.x() - s, g.y() - s);
    cairo_line_to(cr, g.x() + s, g.y() + s);
    cairo_move_to(cr, g.x() - s, g.y() + s);
    cairo_line_to(cr, g.x() + s, g.y() - s);
    set_colour(cr, colour);
    stroke_px(cr, 1.5 * lw);
  }

  // estimated landmarks: only the final estimates are stored
  if (frame.final) {
    const double s = style_.marker_size * l.scale * 1.2;
    for (const LandmarkEstimate& m : trial_.landmark_estimates()) {
      cairo_save(cr);
      cairo_transform(cr, &l.world);
      ellipse_path(cr, m.position.head<2>(), m.covariance.topLeftCorner<2, 2>());
      cairo_restore(cr);
      set_colour(cr, style_.estimated_landmark, 0.8);
      stroke_px(cr, std::max(1.0, 0.6 * lw));
      const Eigen::Vector2d p = l.device(m.position.x(), m.position.y(), view_);
      cairo_move_to(cr, p.x() - s, p.y());
      cairo_line_to(cr, p.x() + s, p.y());
      cairo_move_to(cr, p.x(), p.y() - s);
      cairo_line_to(cr, p.x(), p.y() + s);
      set_colour(cr, style_.estimated_landmark);
      stroke_px(cr, std::max(1.0, 0.8 * lw));
    }
  }

  // robots: the true pose filled, the estimate dashed with its 3-sigma ellipse
  for (const RobotFrame& rf : frame.robots) {
    const Rgb& colour = style_.robot_colour(rf.robot);
    const Pose2& e = rf.record.estimated_pose;
    cairo_save(cr);
    cairo_transform(cr, &l.world);
    footprint_path(cr, e, footprint);
    cairo_restore(cr);
    set_colour(cr, colour);
    stroke_px(cr, lw, true, 3.0 * l.scale);
    cairo_save(cr);
    cairo_transform(cr, &l.world);
    const bool ellipse = ellipse_path(cr, e.position(), rf.record.pose_covariance.topLeftCorner<2, 2>());
    cairo_restore(cr);
    if (ellipse) {
      set_colour(cr, colour);
      stroke_px(cr, std::max(1.0, 0.7 * lw));
    }

    const Pose2& t = rf.record.true_pose;
    cairo_save(cr);
    cairo_transform(cr, &l.world);
    footprint_path(cr, t, footprint);
    cairo_restore(cr);
    set_colour(cr, colour);
    cairo_fill_preserve(cr);
    set_colour(cr, style_.text);
    stroke_px(cr, std::max(1.0, 0.6 * lw));
    // heading
    const double reach = cfg.robot.footprint_radius() * 1.3;
    cairo_save(cr);
    cairo_transform(cr, &l.world);
    cairo_move_to(cr, t.x, t.y);
    cairo_line_to(cr, t.x + reach * std::cos(t.theta), t.y + reach * std::sin(t.theta));
    cairo_restore(cr);
    set_colour(cr, style_.text);
    stroke_px(cr, lw);
  }

  cairo_restore(cr);
  if (options_.legend) draw_panel(cr, l, frame);
  cairo_restore(cr);
}

void MapView::draw_panel(cairo_t* cr, const Layout& l, const Frame& frame) {
  const double x0 = l.panel_x, f = l.font, lw = style_.line_width * l.scale;
  cairo_rectangle(cr, x0, 0, l.width - x0, l.height);
  set_colour(cr, style_.panel);
  cairo_fill(cr);
  double y = 1.8 * f;
  auto text = [&](const std::string& s, double size, bool bold = false) {
    set_font(cr, style_, size, bold);
    set_colour(cr, style_.text);
    cairo_move_to(cr, x0 + 0.6 * f, y);
    cairo_show_text(cr, s.c_str());
    y += 1.45 * size;
  };
  const StoredTrial& t = trial_.trial();
  text(t.scenario_name + " · " + t.planner, 1.15 * f, true);
  text(fmt::format("slam {} · {} robot{}", t.slam, frame.robots.size(), frame.robots.size() == 1 ? "" : "s"), 0.85 * f);
  text("trial " + t.trial_id, 0.85 * f);
  y += 0.4 * f;
  text(fmt::format("t = {:.1f} s  (step {})", frame.time, frame.step), f);
  text(fmt::format("explored {:.1f} %", 100.0 * frame.explored_fraction), f);
  if (frame.final && std::isfinite(trial_.map_error_rms()))
    text(fmt::format("map error {:.3f} m rms", trial_.map_error_rms()), f);
  else if (t.slam != "none")
    text(frame.final ? "map error: not recorded" : "map error: at the end", 0.85 * f);
  y += 0.6 * f;

  // legend: one sample glyph and a label per entry
  const double gx = x0 + 0.6 * f, gw = 1.8 * f, tx = gx + gw + 0.5 * f;
  const Rgb& robot = style_.robot_colour(0);
  auto entry = [&](const char* label, auto&& glyph) {
    glyph(gx, y - 0.35 * f);
    set_font(cr, style_, 0.9 * f);
    set_colour(cr, style_.text);
    cairo_move_to(cr, tx, y);
    cairo_show_text(cr, label);
    cairo_new_path(cr);  // the label's end is the current point: the next glyph's arc would start there
    y += 1.35 * f;
  };
  auto line_glyph = [&](const Rgb& c, double width, bool dashed) {
    return [&, width, dashed](double x, double yy) {
      cairo_move_to(cr, x, yy);
      cairo_line_to(cr, x + gw, yy);
      set_colour(cr, c);
      stroke_px(cr, width, dashed, 4.0 * l.scale);
    };
  };
  auto box_glyph = [&](const Rgb& c) {
    return [&](double x, double yy) {
      cairo_rectangle(cr, x + 0.2 * gw, yy - 0.35 * f, 0.6 * gw, 0.7 * f);
      set_colour(cr, c);
      cairo_fill_preserve(cr);
      set_colour(cr, style_.text);
      stroke_px(cr, 0.5);
    };
  };
  entry("wall", line_glyph(style_.wall, style_.wall_width * l.scale, false));
  entry("free", box_glyph(style_.free));
  entry("occupied", box_glyph(style_.occupied));
  entry("unknown", box_glyph(style_.unknown));
  entry("frontier", box_glyph(style_.frontier));
  entry("true pose, path", [&](double x, double yy) {
    cairo_rectangle(cr, x + 0.3 * gw, yy - 0.3 * f, 0.6 * f, 0.6 * f);
    set_colour(cr, robot);
    cairo_fill(cr);
    cairo_move_to(cr, x, yy);
    cairo_line_to(cr, x + 0.3 * gw, yy);
    set_colour(cr, robot);
    stroke_px(cr, lw);
  });
  entry("estimate, 3\u03c3", line_glyph(robot, lw, true));
  entry("target, plan", [&](double x, double yy) {
    const double s = 0.3 * f;
    cairo_move_to(cr, x, yy);
    cairo_line_to(cr, x + gw - 2 * s, yy);
    set_colour(cr, robot);
    stroke_px(cr, lw, true, 1.5 * l.scale);
    const double cx = x + gw - s;
    cairo_move_to(cr, cx - s, yy - s);
    cairo_line_to(cr, cx + s, yy + s);
    cairo_move_to(cr, cx - s, yy + s);
    cairo_line_to(cr, cx + s, yy - s);
    stroke_px(cr, 1.5 * lw);
  });
  entry("camera view", [&](double x, double yy) {
    cairo_move_to(cr, x, yy);
    cairo_line_to(cr, x + gw, yy - 0.45 * f);
    cairo_line_to(cr, x + gw, yy + 0.45 * f);
    cairo_close_path(cr);
    set_colour(cr, robot, std::max(style_.fov_alpha, 0.3));
    cairo_fill(cr);
  });
  entry("true landmark", [&](double x, double yy) {
    cairo_arc(cr, x + 0.5 * gw, yy, style_.marker_size * l.scale, 0.0, 2.0 * kPi);
    set_colour(cr, style_.true_landmark);
    cairo_fill(cr);
  });
  entry("estimated, 3\u03c3", [&](double x, double yy) {
    const double s = 0.35 * f;
    cairo_move_to(cr, x + 0.5 * gw - s, yy);
    cairo_line_to(cr, x + 0.5 * gw + s, yy);
    cairo_move_to(cr, x + 0.5 * gw, yy - s);
    cairo_line_to(cr, x + 0.5 * gw, yy + s);
    set_colour(cr, style_.estimated_landmark);
    stroke_px(cr, std::max(1.0, 0.8 * lw));
  });
  if (options_.laser_rays) entry("laser", line_glyph(style_.laser, lw, false));

  // scale bar at the bottom of the panel
  const double metres = nice_length((l.width - x0 - 1.2 * f) * 0.7 / l.ppm);
  const double bar = metres * l.ppm, by = l.height - 1.6 * f;
  cairo_move_to(cr, gx, by);
  cairo_line_to(cr, gx + bar, by);
  cairo_move_to(cr, gx, by - 0.3 * f);
  cairo_line_to(cr, gx, by + 0.3 * f);
  cairo_move_to(cr, gx + bar, by - 0.3 * f);
  cairo_line_to(cr, gx + bar, by + 0.3 * f);
  set_colour(cr, style_.text);
  stroke_px(cr, std::max(1.5, lw));
  set_font(cr, style_, 0.9 * f);
  cairo_move_to(cr, gx, by - 0.6 * f);
  cairo_show_text(cr, fmt::format("{:g} m", metres).c_str());
}

cairo_surface_t* MapView::render_image(const Frame& frame, int width, int height) {
  if (!frame_image_ || cairo_image_surface_get_width(frame_image_) != width ||
      cairo_image_surface_get_height(frame_image_) != height) {
    if (frame_image_) cairo_surface_destroy(frame_image_);
    frame_image_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    if (cairo_surface_status(frame_image_) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(fmt::format("cannot create a {}x{} image", width, height));
  }
  cairo_t* cr = cairo_create(frame_image_);
  draw(cr, frame, width, height);
  cairo_destroy(cr);
  cairo_surface_flush(frame_image_);
  return frame_image_;
}

void MapView::write(const Frame& frame, ImageFormat format, const std::string& path, int width, int height) {
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (format == ImageFormat::kPng) {
    status = cairo_surface_write_to_png(render_image(frame, width, height), path.c_str());
  } else {
    cairo_surface_t* s = format == ImageFormat::kSvg ? cairo_svg_surface_create(path.c_str(), width, height)
                                                     : cairo_pdf_surface_create(path.c_str(), width, height);
    cairo_t* cr = cairo_create(s);
    draw(cr, frame, width, height);
    cairo_destroy(cr);
    cairo_surface_finish(s);
    status = cairo_surface_status(s);
    cairo_surface_destroy(s);
  }
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(fmt::format("{}: cannot write {}: {}", path, extension(format), cairo_status_to_string(status)));
}

}  // namespace explora::render
