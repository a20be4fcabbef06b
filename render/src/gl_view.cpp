#include "explora/render/gl_view.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "explora/error.h"

namespace explora::render {

GlBackend gl_backend_by_name(const std::string& name, const std::string& source) {
  if (name == "osmesa") return GlBackend::kOsmesa;
  if (name == "egl") return GlBackend::kEgl;
  throw InputError({source, 0, 0}, "gl", name, "must be osmesa or egl");
}

const char* gl_backend_name(GlBackend backend) { return backend == GlBackend::kOsmesa ? "osmesa" : "egl"; }

GlCamera::Mode gl_camera_mode_by_name(const std::string& name, const std::string& source) {
  if (name == "orbit") return GlCamera::Mode::kOrbit;
  if (name == "follow") return GlCamera::Mode::kFollow;
  throw InputError({source, 0, 0}, "camera", name, "must be orbit or follow");
}

namespace {

// every GL entry point is fetched from the backend, so that libOSMesa's and libGL's exported gl*
// symbols never decide which implementation a call reaches
#define EXPLORA_GL_CORE(X)                                                                          \
  X(glViewport) X(glClearColor) X(glClear) X(glEnable) X(glDisable) X(glBlendFunc) X(glMatrixMode) \
  X(glLoadMatrixd) X(glLoadIdentity) X(glBegin) X(glEnd) X(glVertex3d) X(glColor4d) X(glTexCoord2d) \
  X(glGenTextures) X(glBindTexture) X(glTexImage2D) X(glTexParameteri) X(glDeleteTextures)          \
  X(glLineWidth) X(glPointSize) X(glReadPixels) X(glFinish) X(glDepthMask) X(glPixelStorei)          \
  X(glTexEnvi) X(glGetString) X(glPolygonOffset) X(glGetError)
#define EXPLORA_GL_EXT(X)                                                                  \
  X(glGenFramebuffers, PFNGLGENFRAMEBUFFERSPROC) X(glBindFramebuffer, PFNGLBINDFRAMEBUFFERPROC) \
  X(glGenRenderbuffers, PFNGLGENRENDERBUFFERSPROC) X(glBindRenderbuffer, PFNGLBINDRENDERBUFFERPROC) \
  X(glRenderbufferStorage, PFNGLRENDERBUFFERSTORAGEPROC)                                    \
  X(glFramebufferRenderbuffer, PFNGLFRAMEBUFFERRENDERBUFFERPROC)                            \
  X(glCheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC)                              \
  X(glDeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC) X(glDeleteRenderbuffers, PFNGLDELETERENDERBUFFERSPROC)

struct Gl {
#define EXPLORA_DECLARE_CORE(name) decltype(&::name) name = nullptr;
#define EXPLORA_DECLARE_EXT(name, type) type name = nullptr;
  EXPLORA_GL_CORE(EXPLORA_DECLARE_CORE)
  EXPLORA_GL_EXT(EXPLORA_DECLARE_EXT)

  template <class Get> void load(Get&& get, bool need_fbo) {
    std::string missing;
#define EXPLORA_LOAD_CORE(name) \
  name = reinterpret_cast<decltype(name)>(get(#name)); \
  if (!name) missing += " " #name;
#define EXPLORA_LOAD_EXT(name, type) \
  name = reinterpret_cast<type>(get(#name)); \
  if (!name && need_fbo) missing += " " #name;
    EXPLORA_GL_CORE(EXPLORA_LOAD_CORE)
    EXPLORA_GL_EXT(EXPLORA_LOAD_EXT)
    if (!missing.empty()) throw std::runtime_error("OpenGL functions not found:" + missing);
  }
};

using Matrix4 = std::array<double, 16>;  // column-major, as glLoadMatrixd wants

Matrix4 perspective(double fovy_deg, double aspect, double near, double far) {
  const double f = 1.0 / std::tan(0.5 * fovy_deg * kPi / 180.0);
  Matrix4 m{};
  m[0] = f / aspect;
  m[5] = f;
  m[10] = (far + near) / (near - far);
  m[11] = -1.0;
  m[14] = 2.0 * far * near / (near - far);
  return m;
}

Matrix4 look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& centre, Eigen::Vector3d up) {
  const Eigen::Vector3d f = (centre - eye).normalized();
  if (std::abs(f.dot(up.normalized())) > 0.999) up = Eigen::Vector3d(0, 1, 0);  // looking straight down
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Matrix4 m{};
  m[0] = s.x(), m[4] = s.y(), m[8] = s.z();
  m[1] = u.x(), m[5] = u.y(), m[9] = u.z();
  m[2] = -f.x(), m[6] = -f.y(), m[10] = -f.z();
  m[12] = -s.dot(eye), m[13] = -u.dot(eye), m[14] = f.dot(eye);
  m[15] = 1.0;
  return m;
}

Rgb shade(const Rgb& c, double k) { return {c.r * k, c.g * k, c.b * k}; }

}  // namespace

struct GlView::Impl {
  const TrialFrames& trial;
  int width, height;
  GlBackend backend;
  Style style;
  GlOptions options;
  Gl gl;
  // OSMesa
  OSMesaContext osmesa = nullptr;
  std::vector<unsigned char> osmesa_buffer;
  // EGL
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint fbo = 0, colour_rb = 0, depth_rb = 0;

  GLuint floor_texture = 0;
  const StoredGrid* texture_key = nullptr;
  bool texture_loaded = false;
  std::vector<unsigned char> pixels;
  cairo_surface_t* image = nullptr;

  Impl(const TrialFrames& t, int w, int h, GlBackend b, Style s, GlOptions o)
      : trial(t), width(w), height(h), backend(b), style(std::move(s)), options(o) {}

  void make_current() {
    if (backend == GlBackend::kOsmesa) {
      if (!OSMesaMakeCurrent(osmesa, osmesa_buffer.data(), GL_UNSIGNED_BYTE, width, height))
        throw std::runtime_error("OSMesaMakeCurrent failed");
    } else {
      if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
        throw std::runtime_error(fmt::format("eglMakeCurrent failed (0x{:x})", eglGetError()));
      gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    }
  }

  void init_osmesa() {
    osmesa = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!osmesa) throw std::runtime_error("OSMesa: cannot create a context");
    osmesa_buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
    if (!OSMesaMakeCurrent(osmesa, osmesa_buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OSMesaMakeCurrent failed");
    gl.load([](const char* n) { return reinterpret_cast<void*>(OSMesaGetProcAddress(n)); }, false);
  }

  void init_egl() {
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw std::runtime_error("EGL: eglGetPlatformDisplayEXT is missing (no EGL_EXT_platform_base)");
    display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor))
      throw std::runtime_error(fmt::format("EGL: no surfaceless Mesa display (0x{:x})", eglGetError()));
    if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: desktop OpenGL is not supported");
    const EGLint attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    // surfaceless displays may list no configs; a context without one draws into FBOs anyway
    if (!eglChooseConfig(display, attributes, &config, 1, &count) || count < 1) config = EGL_NO_CONFIG_KHR;
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);  // compatibility profile
    if (context == EGL_NO_CONTEXT) throw std::runtime_error(fmt::format("EGL: cannot create a context (0x{:x})", eglGetError()));
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
      throw std::runtime_error(fmt::format("eglMakeCurrent failed (0x{:x})", eglGetError()));
    gl.load([](const char* n) { return reinterpret_cast<void*>(eglGetProcAddress(n)); }, true);
    // no window: draw into a framebuffer object
    gl.glGenFramebuffers(1, &fbo);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.glGenRenderbuffers(1, &colour_rb);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, colour_rb);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
    gl.glGenRenderbuffers(1, &depth_rb);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    if (gl.glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("EGL: the off-screen framebuffer is incomplete");
  }

  void colour(const Rgb& c, double a = 1.0) { gl.glColor4d(c.r, c.g, c.b, a); }

  void upload_floor(const Frame& frame) {
    if (texture_loaded && texture_key == frame.grid) return;
    const GridGeometry g = frame.grid ? frame.grid->geometry : trial.world().geometry();
    std::vector<unsigned char> rgba(static_cast<std::size_t>(g.size()) * 4);
    auto put = [&](int cell, const Rgb& c) {
      unsigned char* p = &rgba[static_cast<std::size_t>(cell) * 4];
      p[0] = static_cast<unsigned char>(std::lround(c.r * 255));
      p[1] = static_cast<unsigned char>(std::lround(c.g * 255));
      p[2] = static_cast<unsigned char>(std::lround(c.b * 255));
      p[3] = 255;
    };
    const bool have = frame.grid && static_cast<int>(frame.grid->states.size()) == g.size();
    for (int c = 0; c < g.size(); ++c) {
      const auto s = have ? static_cast<CellState>(frame.grid->states[c]) : CellState::kUnknown;
      put(c, s == CellState::kFree ? style.free : s == CellState::kOccupied ? style.occupied : style.unknown);
    }
    if (have && frame.frontier_cells)
      for (const int c : *frame.frontier_cells) put(c, style.frontier);
    if (!floor_texture) gl.glGenTextures(1, &floor_texture);
    gl.glBindTexture(GL_TEXTURE_2D, floor_texture);
    gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    // row 0 of the grid is its south edge: texture t = 0 there
    gl.glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, g.width, g.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    texture_key = frame.grid;
    texture_loaded = true;
  }

  void draw_walls(bool transparent) {
    const double h = options.wall_height;
    const Rgb base = Rgb::hex(kGlWallColour);
    const Eigen::Vector2d light = Eigen::Vector2d(0.6, 0.8).normalized();
    gl.glBegin(GL_QUADS);
    for (const Segment& s : trial.scenario().all_segments()) {
      const Eigen::Vector2d d = s.b - s.a;
      if (d.norm() < 1e-9) continue;
      const Eigen::Vector2d n(-d.y() / d.norm(), d.x() / d.norm());
      colour(shade(base, 0.65 + 0.35 * std::abs(n.dot(light))), transparent ? 0.45 : 1.0);
      gl.glVertex3d(s.a.x(), s.a.y(), 0.0);
      gl.glVertex3d(s.b.x(), s.b.y(), 0.0);
      gl.glVertex3d(s.b.x(), s.b.y(), h);
      gl.glVertex3d(s.a.x(), s.a.y(), h);
    }
    gl.glEnd();
  }

  void draw_robot(const RobotFrame& rf, const std::vector<Eigen::Vector2d>& footprint) {
    const Rgb& c = style.robot_colour(rf.robot);
    const Pose2& p = rf.record.true_pose;
    constexpr double kHeight = 0.4;
    std::vector<Eigen::Vector2d> w;
    for (const auto& q : footprint) w.push_back(p.transform(q));
    gl.glBegin(GL_QUADS);
    for (std::size_t i = 0; i < w.size(); ++i) {
      const auto& a = w[i];
      const auto& b = w[(i + 1) % w.size()];
      colour(shade(c, i % 2 ? 0.75 : 0.9));
      gl.glVertex3d(a.x(), a.y(), 0.0);
      gl.glVertex3d(b.x(), b.y(), 0.0);
      gl.glVertex3d(b.x(), b.y(), kHeight);
      gl.glVertex3d(a.x(), a.y(), kHeight);
    }
    gl.glEnd();
    gl.glBegin(GL_POLYGON);  // the footprint is convex in practice
    colour(c);
    for (const auto& q : w) gl.glVertex3d(q.x(), q.y(), kHeight);
    gl.glEnd();
    // heading and the estimated footprint on the floor
    gl.glLineWidth(2.0f);
    gl.glBegin(GL_LINES);
    colour(style.text);
    const double reach = 1.3 * trial.config().robot.footprint_radius();
    gl.glVertex3d(p.x, p.y, kHeight + 0.01);
    gl.glVertex3d(p.x + reach * std::cos(p.theta), p.y + reach * std::sin(p.theta), kHeight + 0.01);
    gl.glEnd();
    gl.glBegin(GL_LINE_LOOP);
    colour(c);
    for (const auto& q : footprint) {
      const Eigen::Vector2d e = rf.record.estimated_pose.transform(q);
      gl.glVertex3d(e.x(), e.y(), 0.02);
    }
    gl.glEnd();
    // camera frustum, drawn to 1.5 m (or the camera's range when shorter)
    const CameraConfig& cam = trial.config().camera;
    const double depth = std::min(1.5, cam.range_max);
    const double hw = depth * 0.5 * cam.width_px / cam.focal_px, hh = depth * 0.5 * cam.height_px / cam.focal_px;
    const Eigen::Vector2d o = p.transform({cam.offset_x, cam.offset_y});
    const Eigen::Vector3d eye(o.x(), o.y(), cam.offset_z);
    std::array<Eigen::Vector3d, 4> corners;
    const double ch = std::cos(p.theta), sh = std::sin(p.theta);
    const std::array<std::array<double, 2>, 4> lr = {{{hw, hh}, {-hw, hh}, {-hw, -hh}, {hw, -hh}}};
    for (int i = 0; i < 4; ++i) {
      const double fx = depth, ly = lr[i][0];
      corners[i] = eye + Eigen::Vector3d(ch * fx - sh * ly, sh * fx + ch * ly, lr[i][1]);
    }
    gl.glLineWidth(1.5f);
    gl.glBegin(GL_LINES);
    colour(shade(c, 0.6));
    for (int i = 0; i < 4; ++i) {
      gl.glVertex3d(eye.x(), eye.y(), eye.z());
      gl.glVertex3d(corners[i].x(), corners[i].y(), corners[i].z());
      gl.glVertex3d(corners[i].x(), corners[i].y(), corners[i].z());
      gl.glVertex3d(corners[(i + 1) % 4].x(), corners[(i + 1) % 4].y(), corners[(i + 1) % 4].z());
    }
    gl.glEnd();
  }

  cairo_surface_t* render(const Frame& frame, const GlCamera& camera) {
    make_current();
    gl.glViewport(0, 0, width, height);
    const Rgb sky = Rgb::hex(kGlSkyColour);
    gl.glClearColor(static_cast<GLfloat>(sky.r), static_cast<GLfloat>(sky.g), static_cast<GLfloat>(sky.b), 1.0f);
    gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.glEnable(GL_DEPTH_TEST);
    gl.glDisable(GL_CULL_FACE);
    gl.glDisable(GL_LIGHTING);

    const Bounds& b = trial.scenario().bounds;
    const Eigen::Vector3d centre(0.5 * (b.xmin + b.xmax), 0.5 * (b.ymin + b.ymax), 0.0);
    Eigen::Vector3d eye, target;
    if (camera.mode == GlCamera::Mode::kFollow && !frame.robots.empty()) {
      const RobotFrame& rf = frame.robots[std::clamp<std::size_t>(camera.robot, 0, frame.robots.size() - 1)];
      const Pose2& p = rf.record.true_pose;
      const Eigen::Vector3d heading(std::cos(p.theta), std::sin(p.theta), 0.0);
      eye = Eigen::Vector3d(p.x, p.y, 3.0) - 3.5 * heading;
      target = Eigen::Vector3d(p.x, p.y, 0.3) + 2.0 * heading;
    } else {
      const double radius = 0.5 * std::hypot(b.width(), b.height());
      const double d = camera.distance > 0 ? camera.distance : 1.05 * radius / std::sin(0.5 * camera.fov_deg * kPi / 180.0);
      const double az = camera.azimuth_deg * kPi / 180.0, el = camera.elevation_deg * kPi / 180.0;
      eye = centre + d * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      target = centre;
    }
    const Matrix4 proj = perspective(camera.fov_deg, static_cast<double>(width) / height, 0.1, 1000.0);
    const Matrix4 view = look_at(eye, target, {0, 0, 1});
    gl.glMatrixMode(GL_PROJECTION);
    gl.glLoadMatrixd(proj.data());
    gl.glMatrixMode(GL_MODELVIEW);
    gl.glLoadMatrixd(view.data());

    // floor textured with the estimated grid
    upload_floor(frame);
    const GridGeometry g = frame.grid ? frame.grid->geometry : trial.world().geometry();
    gl.glEnable(GL_TEXTURE_2D);
    gl.glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    gl.glEnable(GL_POLYGON_OFFSET_FILL);
    gl.glPolygonOffset(1.0f, 1.0f);  // the floor loses depth ties against lines drawn on it
    const double x0 = g.origin_x, y0 = g.origin_y, x1 = x0 + g.width * g.resolution, y1 = y0 + g.height * g.resolution;
    gl.glBegin(GL_QUADS);
    gl.glTexCoord2d(0, 0), gl.glVertex3d(x0, y0, 0);
    gl.glTexCoord2d(1, 0), gl.glVertex3d(x1, y0, 0);
    gl.glTexCoord2d(1, 1), gl.glVertex3d(x1, y1, 0);
    gl.glTexCoord2d(0, 1), gl.glVertex3d(x0, y1, 0);
    gl.glEnd();
    gl.glDisable(GL_POLYGON_OFFSET_FILL);
    gl.glDisable(GL_TEXTURE_2D);

    if (!options.transparent_walls) draw_walls(false);

    const std::vector<Eigen::Vector2d> footprint = trial.config().robot.footprint_points();
    for (const RobotFrame& rf : frame.robots) draw_robot(rf, footprint);

    // landmarks: true ones green, final estimates vermillion
    gl.glPointSize(5.0f);
    gl.glBegin(GL_POINTS);
    colour(style.true_landmark);
    for (const Landmark& m : trial.scenario().landmarks) gl.glVertex3d(m.position.x(), m.position.y(), m.position.z());
    if (frame.final) {
      colour(style.estimated_landmark);
      for (const LandmarkEstimate& m : trial.landmark_estimates()) gl.glVertex3d(m.position.x(), m.position.y(), m.position.z());
    }
    gl.glEnd();

    if (options.transparent_walls) {
      gl.glEnable(GL_BLEND);
      gl.glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      gl.glDepthMask(GL_FALSE);
      draw_walls(true);
      gl.glDepthMask(GL_TRUE);
      gl.glDisable(GL_BLEND);
    }
    gl.glFinish();

    pixels.resize(static_cast<std::size_t>(width) * height * 4);
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    if (!image) image = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    cairo_surface_flush(image);
    unsigned char* data = cairo_image_surface_get_data(image);
    const int stride = cairo_image_surface_get_stride(image);
    // GL rows are bottom-up RGBA; Cairo's are top-down native-endian ARGB
    for (int y = 0; y < height; ++y) {
      const unsigned char* src = &pixels[static_cast<std::size_t>(height - 1 - y) * width * 4];
      auto* dst = reinterpret_cast<std::uint32_t*>(data + y * stride);
      for (int x = 0; x < width; ++x, src += 4)
        dst[x] = 0xff000000u | std::uint32_t{src[0]} << 16 | std::uint32_t{src[1]} << 8 | src[2];
    }
    cairo_surface_mark_dirty(image);
    return image;
  }

  ~Impl() {
    if (image) cairo_surface_destroy(image);
    if (backend == GlBackend::kOsmesa) {
      if (osmesa) {
        if (floor_texture && gl.glDeleteTextures) gl.glDeleteTextures(1, &floor_texture);
        OSMesaDestroyContext(osmesa);
      }
    } else if (display != EGL_NO_DISPLAY) {
      if (context != EGL_NO_CONTEXT && eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
        if (floor_texture) gl.glDeleteTextures(1, &floor_texture);
        if (fbo) gl.glDeleteFramebuffers(1, &fbo);
        if (colour_rb) gl.glDeleteRenderbuffers(1, &colour_rb);
        if (depth_rb) gl.glDeleteRenderbuffers(1, &depth_rb);
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      }
      if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
      eglTerminate(display);
    }
  }
};

GlView::GlView(const TrialFrames& trial, int width, int height, GlBackend backend, Style style, GlOptions options) {
  if (width <= 0 || height <= 0) throw std::runtime_error(fmt::format("3D view: bad size {}x{}", width, height));
  if (style.robots.empty()) style.robots = default_style().robots;
  impl_ = std::make_unique<Impl>(trial, width, height, backend, std::move(style), options);
  if (backend == GlBackend::kOsmesa) impl_->init_osmesa();
  else impl_->init_egl();
}

GlView::~GlView() = default;

cairo_surface_t* GlView::render_image(const Frame& frame, const GlCamera& camera) { return impl_->render(frame, camera); }

std::string GlView::renderer() const {
  impl_->make_current();
  const auto* s = reinterpret_cast<const char*>(impl_->gl.glGetString(GL_RENDERER));
  return s ? s : "";
}

}  // namespace explora::render
