// explora render DB --trial ID [--at STEP | --every K | --final] [--view 2d|3d|both]
//                [--format png|svg|pdf] [--size WxH] [--style default|lecture] [-o DIR]
//                [--video FILE.mp4|FILE.webm] [--fps N] [--laser] [--camera orbit|follow]
//                [--gl auto|egl|osmesa] [--transparent-walls]
#include <cairo.h>
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>

#include "commands.h"
#include "explora/error.h"
#include "explora/render/gl_view.h"
#include "explora/render/map_view.h"
#include "explora/render/trial_frames.h"
#include "explora/render/video.h"
#include "explora/store.h"

namespace explora::cli {
namespace {

struct RenderOptions {
  std::string db;
  std::string trial;
  std::optional<int> at;
  int every = 0;
  bool final = false;
  std::string view = "2d";
  std::string format = "png";
  std::string size = "1280x720";
  std::string style = "default";
  std::string out_dir = ".";
  std::string video;
  double fps = 20.0;
  bool laser = false;
  std::string camera = "orbit";
  int follow_robot = 0;
  std::string gl = "auto";
  bool transparent_walls = false;
  bool quiet = false;
};

std::pair<int, int> parse_size(const std::string& s) {
  static const std::regex re(R"((\d{1,5})x(\d{1,5}))");
  std::smatch m;
  if (!std::regex_match(s, m, re) || std::stoi(m[1]) < 16 || std::stoi(m[2]) < 16)
    throw InputError({"--size", 0, 0}, "size", s, "must be WIDTHxHEIGHT in pixels, each at least 16");
  return {std::stoi(m[1]), std::stoi(m[2])};
}

// the GL view of the chosen backend; "auto" tries EGL surfaceless, then OSMesa
std::unique_ptr<render::GlView> make_gl_view(const render::TrialFrames& trial, int w, int h, const RenderOptions& o) {
  render::GlOptions gl_options;
  gl_options.transparent_walls = o.transparent_walls;
  const render::Style style = render::style_by_name(o.style, "--style");
  if (o.gl != "auto") return std::make_unique<render::GlView>(trial, w, h, render::gl_backend_by_name(o.gl, "--gl"), style, gl_options);
  try {
    return std::make_unique<render::GlView>(trial, w, h, render::GlBackend::kEgl, style, gl_options);
  } catch (const std::runtime_error& e) {
    if (!o.quiet) std::cerr << "EGL unavailable (" << e.what() << "), using OSMesa\n";
    return std::make_unique<render::GlView>(trial, w, h, render::GlBackend::kOsmesa, style, gl_options);
  }
}

int run(const RenderOptions& o) {
  if (o.view != "2d" && o.view != "3d" && o.view != "both")
    throw InputError({"--view", 0, 0}, "view", o.view, "must be 2d, 3d or both");
  const render::ImageFormat format = render::image_format_by_name(o.format, "--format");
  auto [width, height] = parse_size(o.size);
  render::GlCamera camera;
  camera.mode = render::gl_camera_mode_by_name(o.camera, "--camera");
  camera.robot = o.follow_robot;
  if (!o.video.empty()) render::video_codec_for(o.video);  // a bad name fails before any work

  const auto store = Store::open(o.db, OpenMode::kReadOnly);
  const auto trial = render::TrialFrames::load(*store, o.trial);
  render::MapOptions map_options;
  map_options.laser_rays = o.laser;
  const bool want_2d = o.view != "3d", want_3d = o.view != "2d";
  std::unique_ptr<render::MapView> map;
  if (want_2d) map = std::make_unique<render::MapView>(*trial, render::style_by_name(o.style, "--style"), map_options);

  // which steps: one (--at / --final), every K-th, or (video default) all recorded ones
  std::vector<int> steps;
  const int every = o.every > 0 ? o.every : (o.video.empty() ? 0 : 1);
  if (o.at) {
    steps.push_back(*o.at);
  } else if (every > 0) {
    for (std::size_t i = 0; i < trial->steps().size(); i += static_cast<std::size_t>(every)) steps.push_back(trial->steps()[i]);
    if (steps.back() != trial->last_step()) steps.push_back(trial->last_step());
  } else {
    steps.push_back(trial->last_step());
  }

  if (!o.video.empty()) {
    // yuv420p needs even sizes
    const int w = width & ~1, h = height & ~1;
    if ((w != width || h != height) && !o.quiet) std::cerr << fmt::format("video size {}x{} (even)\n", w, h);
    std::unique_ptr<render::GlView> gl;
    if (want_3d) gl = make_gl_view(*trial, w, h, o);
    const int total_w = want_2d && want_3d ? 2 * w : w;
    render::VideoWriter video(o.video, total_w, h, o.fps);
    cairo_surface_t* canvas = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, total_w, h);
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> canvas_owner(canvas, cairo_surface_destroy);
    render::Progress progress("video " + o.video, static_cast<int>(steps.size()), o.quiet);
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const render::Frame frame = trial->frame(steps[i]);
      cairo_surface_t* out = nullptr;
      if (want_2d && want_3d) {
        cairo_t* cr = cairo_create(canvas);
        cairo_set_source_surface(cr, map->render_image(frame, w, h), 0, 0);
        cairo_paint(cr);
        cairo_set_source_surface(cr, gl->render_image(frame, camera), w, 0);
        cairo_paint(cr);
        cairo_destroy(cr);
        cairo_surface_flush(canvas);
        out = canvas;
      } else {
        out = want_2d ? map->render_image(frame, w, h) : gl->render_image(frame, camera);
      }
      video.add_frame(cairo_image_surface_get_data(out), cairo_image_surface_get_stride(out));
      progress.update(static_cast<int>(i + 1));
    }
    video.close();
    progress.finish();
    std::cout << fmt::format("{} ({} frames, {}x{}, {:g} fps)\n", o.video, video.frames(), total_w, h, o.fps);
    return 0;
  }

  std::filesystem::create_directories(o.out_dir);
  std::unique_ptr<render::GlView> gl;
  if (want_3d) gl = make_gl_view(*trial, width, height, o);
  for (const int step : steps) {
    const render::Frame frame = trial->frame(step);
    const std::string stem = fmt::format("{}/{}_step{:06d}", o.out_dir, o.trial, frame.step);
    if (want_2d) {
      const std::string path = fmt::format("{}_2d.{}", stem, render::extension(format));
      map->write(frame, format, path, width, height);
      std::cout << path << "\n";
    }
    if (want_3d) {
      // the 3D view is a raster whatever the format
      const std::string path = stem + "_3d.png";
      const cairo_status_t status = cairo_surface_write_to_png(gl->render_image(frame, camera), path.c_str());
      if (status != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(path + ": cannot write PNG: " + cairo_status_to_string(status));
      std::cout << path << "\n";
    }
  }
  return 0;
}

}  // namespace

Action add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "draw a recorded trial: 2D maps, 3D views, videos (read-only)");
  cmd->add_option("db", o->db, "SQLite database of recorded trials")->required()->check(CLI::ExistingFile);
  cmd->add_option("--trial", o->trial, "trial id (explora summary lists them)")->required();
  auto* at = cmd->add_option_function<int>("--at", [o](int s) { o->at = s; }, "draw one step");
  auto* every = cmd->add_option("--every", o->every, "draw every K-th recorded step")->check(CLI::PositiveNumber);
  auto* final = cmd->add_flag("--final", o->final, "draw the last step (the default)");
  at->excludes(every)->excludes(final);
  every->excludes(final);
  cmd->add_option("--view", o->view, "2d, 3d or both")->capture_default_str();
  cmd->add_option("--format", o->format, "png, svg or pdf (2D; 3D is always PNG)")->capture_default_str();
  cmd->add_option("--size", o->size, "WIDTHxHEIGHT in pixels (of each view)")->capture_default_str();
  cmd->add_option("--style", o->style, "default or lecture (large fonts, thick lines, print-safe colours)")->capture_default_str();
  cmd->add_option("-o,--out", o->out_dir, "directory for the pictures")->capture_default_str();
  cmd->add_option("--video", o->video, "make one video instead: FILE.mp4 (H.264) or FILE.webm (VP9), via ffmpeg");
  cmd->add_option("--fps", o->fps, "video frames per second")->check(CLI::Range(1.0, 240.0))->capture_default_str();
  cmd->add_flag("--laser", o->laser, "draw laser rays (recomputed from the true pose and walls)");
  cmd->add_option("--camera", o->camera, "3D camera: orbit or follow")->capture_default_str();
  cmd->add_option("--follow-robot", o->follow_robot, "robot the follow camera trails")->check(CLI::NonNegativeNumber);
  cmd->add_option("--gl", o->gl, "3D backend: auto (EGL, then OSMesa), egl or osmesa")->capture_default_str();
  cmd->add_flag("--transparent-walls", o->transparent_walls, "3D walls at 45 % opacity");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress output");
  return [o] { return run(*o); };
}

}  // namespace explora::cli
