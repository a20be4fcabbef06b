// explora.render(): one frame of a recorded trial as an RGBA numpy array, drawn by the same
// views as `explora render` (Cairo for 2D, OSMesa or EGL for 3D), and PNG bytes for notebooks.
#include <cairo.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "explora/error.h"
#include "explora/render/gl_view.h"
#include "explora/render/map_view.h"
#include "explora/render/trial_frames.h"
#include "explora/store.h"
#include "module.h"

namespace explora::python {
namespace {

// Cairo's ARGB32 is premultiplied, native-endian 32-bit words: un-premultiply into RGBA bytes
void copy_rgba(cairo_surface_t* surface, int width, int height, std::uint8_t* out) {
  cairo_surface_flush(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width; ++x) {
      const std::uint32_t p = row[x];
      const unsigned a = p >> 24, r = (p >> 16) & 0xff, g = (p >> 8) & 0xff, b = p & 0xff;
      std::uint8_t* o = out + (static_cast<std::ptrdiff_t>(y) * width + x) * 4;
      if (a == 0) {
        o[0] = o[1] = o[2] = o[3] = 0;
      } else {
        o[0] = static_cast<std::uint8_t>((r * 255 + a / 2) / a);
        o[1] = static_cast<std::uint8_t>((g * 255 + a / 2) / a);
        o[2] = static_cast<std::uint8_t>((b * 255 + a / 2) / a);
        o[3] = static_cast<std::uint8_t>(a);
      }
    }
  }
}

py::array_t<std::uint8_t> render(const std::string& db, const std::string& trial_id, std::optional<int> step,
                                 const std::string& view, int width, int height, const std::string& style_name,
                                 const std::string& gl) {
  if (view != "2d" && view != "3d") throw InputError({"render", 0, 0}, "view", view, "must be 2d or 3d");
  if (width < 16 || height < 16)
    throw InputError({"render", 0, 0}, "size", std::to_string(width) + "x" + std::to_string(height),
                     "must be at least 16 x 16 pixels");
  py::array_t<std::uint8_t> out({height, width, 4});
  std::uint8_t* pixels = out.mutable_data();
  {
    py::gil_scoped_release release;
    const auto store = Store::open(db, OpenMode::kReadOnly);
    const auto trial = render::TrialFrames::load(*store, trial_id);
    const render::Frame frame = trial->frame(step.value_or(trial->last_step()));
    const render::Style style = render::style_by_name(style_name, "render()");
    if (view == "2d") {
      render::MapView map(*trial, style);
      copy_rgba(map.render_image(frame, width, height), width, height, pixels);
    } else {
      render::GlView gl_view(*trial, width, height, render::gl_backend_by_name(gl, "render()"), style);
      copy_rgba(gl_view.render_image(frame, render::GlCamera{}), width, height, pixels);
    }
  }
  return out;
}

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// PNG bytes of an (H, W, 4) RGBA or (H, W, 3) RGB uint8 array
py::bytes png(const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& image) {
  if (image.ndim() != 3 || (image.shape(2) != 4 && image.shape(2) != 3))
    throw InputError({"png", 0, 0}, "shape", std::to_string(image.ndim()) + " dimensions",
                     "must be (height, width, 4) RGBA or (height, width, 3) RGB");
  const int height = static_cast<int>(image.shape(0)), width = static_cast<int>(image.shape(1));
  const int channels = static_cast<int>(image.shape(2));
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const std::uint8_t* in = image.data();
  for (int y = 0; y < height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p = in + (static_cast<std::ptrdiff_t>(y) * width + x) * channels;
      const unsigned a = channels == 4 ? p[3] : 255;
      auto pre = [a](unsigned c) { return (c * a + 127) / 255; };
      row[x] = (a << 24) | (pre(p[0]) << 16) | (pre(p[1]) << 8) | pre(p[2]);
    }
  }
  cairo_surface_mark_dirty(surface);
  std::string bytes;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append_bytes, &bytes);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string("PNG encoding: ") + cairo_status_to_string(status));
  return py::bytes(bytes);
}

}  // namespace

void bind_render(py::module_& m) {
  m.def("_render", &render, py::arg("db"), py::arg("trial_id"), py::arg("step"), py::arg("view"), py::arg("width"),
        py::arg("height"), py::arg("style"), py::arg("gl"));
  m.def("_png", &png, py::arg("image"));
}

}  // namespace explora::python
