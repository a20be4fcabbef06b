#include "explora/render/style.h"

#include "explora/error.h"

namespace explora::render {

Style default_style() {
  Style s;
  s.robots = {Rgb::hex(0x1f77b4), Rgb::hex(0x9467bd), Rgb::hex(0xe377c2), Rgb::hex(0x8c564b), Rgb::hex(0x17becf)};
  return s;
}

Style lecture_style() {
  Style s;
  s.name = "lecture";
  s.font_size = 22.0;
  s.wall_width = 4.0;
  s.line_width = 3.0;
  s.marker_size = 5.0;
  // light cells so that dark lines stay readable on paper and projectors
  s.free = Rgb::hex(0xffffff);
  s.occupied = Rgb::hex(0x000000);
  s.unknown = Rgb::hex(0xd0d0d0);
  s.frontier = Rgb::hex(0x56b4e9);          // Okabe-Ito sky blue
  s.wall = Rgb::hex(0x000000);
  s.true_landmark = Rgb::hex(0x009e73);     // bluish green
  s.estimated_landmark = Rgb::hex(0xd55e00);  // vermillion
  s.laser = Rgb::hex(0xf0e442);             // yellow
  s.robots = {Rgb::hex(0x0072b2), Rgb::hex(0xcc79a7), Rgb::hex(0xe69f00), Rgb::hex(0x000000), Rgb::hex(0x56b4e9)};
  s.fov_alpha = 0.25;
  return s;
}

Style style_by_name(const std::string& name, const std::string& source) {
  if (name == "default") return default_style();
  if (name == "lecture") return lecture_style();
  throw InputError({source, 0, 0}, "style", name, "must be default or lecture");
}

}  // namespace explora::render
