// How the pictures look: colours, line widths and fonts, chosen by name (default, lecture).
#pragma once

#include <string>
#include <vector>

namespace explora::render {

/// A colour with components in 0..1.
struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
  /// From 0xRRGGBB.
  static constexpr Rgb hex(unsigned v) {
    return {((v >> 16) & 0xff) / 255.0, ((v >> 8) & 0xff) / 255.0, (v & 0xff) / 255.0};
  }
};

struct Style {
  std::string name = "default";
  std::string font = "DejaVu Sans";  // pinned: bundled with every Debian image (fonts-dejavu-core)
  double font_size = 13.0;           // px at 1280x720; scaled with the image height
  double wall_width = 2.0;           // px
  double line_width = 1.5;           // px, trajectories, outlines, ellipses
  double marker_size = 3.0;          // px, landmark markers
  Rgb background = Rgb::hex(0xffffff);
  Rgb free = Rgb::hex(0xf4f4f4);
  Rgb occupied = Rgb::hex(0x202020);
  Rgb unknown = Rgb::hex(0x9aa5b1);
  Rgb frontier = Rgb::hex(0x00b4d8);
  Rgb wall = Rgb::hex(0xc0392b);
  Rgb true_landmark = Rgb::hex(0x1e8449);
  Rgb estimated_landmark = Rgb::hex(0xd35400);
  Rgb laser = Rgb::hex(0xf1c40f);
  Rgb text = Rgb::hex(0x111111);
  Rgb panel = Rgb::hex(0xffffff);
  std::vector<Rgb> robots;  // one colour per robot, cycled
  double fov_alpha = 0.18;  // fill opacity of the camera field of view

  const Rgb& robot_colour(int robot) const { return robots[static_cast<std::size_t>(robot) % robots.size()]; }
};

/// The screen style: thin lines, the cell colours of grid_image.h.
Style default_style();
/// For slides and print: large fonts, thick lines, colours that survive grey-scale printing
/// (Okabe-Ito palette).
Style lecture_style();
/// "default" or "lecture"; throws InputError naming the value otherwise.
Style style_by_name(const std::string& name, const std::string& source = "style");

}  // namespace explora::render
