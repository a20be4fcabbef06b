#include "explora/report/charts.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace explora::report {
namespace {

TEST(Charts, ParetoFrontKeepsTheUnbeatenPoints) {
  std::vector<ScatterPoint> p = {{1, 5, 0, "a"}, {2, 3, 0, "b"}, {3, 4, 0, "c"}, {4, 1, 0, "d"}, {5, 1, 0, "e"}, {NAN, 0, 0, "f"}};
  // c is beaten by b (lower x and y), e by d (same y, lower x), f has no x
  EXPECT_EQ(pareto_front(p), (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_TRUE(pareto_front({}).empty());
}

// pixels of one colour per image column
std::map<int, int> column_heights(cairo_surface_t* s, unsigned rgb) {
  cairo_surface_flush(s);
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  std::map<int, int> out;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto* px = reinterpret_cast<const std::uint32_t*>(data + y * stride) + x;
      if ((*px & 0xffffff) == rgb) ++out[x];
    }
  return out;
}

TEST(Charts, BarHeightsAreProportionalToValues) {
  BarChart c;
  c.title = "t";
  c.y_label = "y";
  c.categories = {"1", "2"};
  c.series = {{"only", {10, 5}, {NAN, NAN}, {NAN, NAN}}};
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 600, 400);
  cairo_t* cr = cairo_create(s);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  draw_chart(cr, c, 600, 400);
  cairo_destroy(cr);
  const auto cols = column_heights(s, series_colour(0));
  cairo_surface_destroy(s);
  // the legend swatch is 12 px high; bar columns are the tall ones, in two runs
  int first = 0, second = 0, runs = 0, last_x = -10;
  for (const auto& [x, n] : cols) {
    if (n <= 12) continue;
    if (x != last_x + 1) ++runs;
    last_x = x;
    (runs == 1 ? first : second) = std::max(runs == 1 ? first : second, n);
  }
  EXPECT_EQ(runs, 2);
  ASSERT_GT(second, 0);
  EXPECT_NEAR(static_cast<double>(first) / second, 2.0, 0.05);
}

TEST(Charts, EveryKindWritesAnSvgWithItsTitle) {
  const auto dir = std::filesystem::temp_directory_path() / ("explora_charts_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  BoxChart box{"Box title", "s", {"a"}, {{"a (1)", 0, {1, 2, 3, 4, 100}}}};
  BandChart band{"Band title", "t", "f", {{"a", {0, 1, 2}, {0.1, 0.5, 0.9}, {0, 0.4, 0.8}, {0.2, 0.6, 1}}}, true};
  ScatterChart scatter{"Scatter title", "x", "y", {"a"}, {{1, 2, 0, "1"}, {2, 1, 0, "2"}}};
  BarChart bars{"Bars title", "x", "y", {"1"}, {{"a", {3}, {2}, {4}}}};
  int i = 0;
  const auto svg_of = [&](const Chart& c) {
    const auto path = dir / ("c" + std::to_string(i++) + ".svg");
    write_chart_svg(c, path.string(), 900, 480);
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  // Cairo writes text as glyph outlines, each drawn glyph one <use> of its symbol
  const auto glyphs_drawn = [](const std::string& svg) {
    std::size_t n = 0;
    for (std::size_t at = svg.find("href=\"#glyph"); at != std::string::npos; at = svg.find("href=\"#glyph", at + 1)) ++n;
    return n;
  };
  const std::vector<std::string> titles{"Box title", "Band title", "Scatter title", "Bars title"};
  int k = 0;
  for (const Chart& c : std::vector<Chart>{box, band, scatter, bars}) {
    EXPECT_EQ(chart_title(c), titles[k++]);
    const std::string svg = svg_of(c);
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_GT(svg.size(), 1000u) << chart_title(c);  // glyphs and shapes, not an empty page
    // the title is drawn: three more letters in it, three more glyphs on the page
    Chart longer = c;
    std::visit([](auto& chart) { chart.title += "XYZ"; }, longer);
    EXPECT_EQ(glyphs_drawn(svg_of(longer)), glyphs_drawn(svg) + 3) << chart_title(c);
  }
  EXPECT_THROW(write_chart_svg(bars, (dir / "no/such/dir/x.svg").string(), 100, 100), std::runtime_error);
  std::filesystem::remove_all(dir);
}

// A circle starts its own path: once a point's label was drawn, its end was the current point,
// and the next circle (the Pareto front's ring) was joined to it by a line, which drew a front
// from the unbeaten point to a dominated one. In Cairo's SVG a circle is curves only (C), so
// no path may hold both curves and straight segments (L)
TEST(Charts, CirclesAreNotJoinedToTheLabelBeforeThem) {
  const auto path = std::filesystem::temp_directory_path() / ("explora_pareto_" + std::to_string(::getpid()) + ".svg");
  ScatterChart scatter{"Pareto", "time", "error", {"a", "b"}, {{100, 0.1, 0, "1"}, {300, 0.5, 1, "3"}, {200, 0.4, 0, "5"}}};
  write_chart_svg(scatter, path.string(), 900, 480);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string svg = text.str();
  // the drawing after the glyph outlines, which mix curves and lines of their own (<defs>)
  const std::size_t defs = svg.find("</defs>");
  int paths = 0, circles = 0;
  for (std::size_t at = svg.find(" d=\"", defs == std::string::npos ? 0 : defs); at != std::string::npos;
       at = svg.find(" d=\"", at + 1)) {
    const std::size_t end = svg.find('"', at + 4);
    const std::string d = svg.substr(at + 4, end - at - 4);
    ++paths;
    if (d.find('C') == std::string::npos) continue;
    ++circles;
    EXPECT_EQ(d.find('L'), std::string::npos) << "a circle joined to a line: " << d.substr(0, 120);
  }
  EXPECT_GE(circles, 4) << paths << " paths";  // three points and the front's ring at least
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace explora::report
