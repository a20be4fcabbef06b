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
  for (const Chart& c : std::vector<Chart>{box, band, scatter, bars}) {
    const auto path = dir / ("c" + std::to_string(i++) + ".svg");
    write_chart_svg(c, path.string(), 900, 480);
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("<svg"), std::string::npos);
    EXPECT_GT(text.str().size(), 1000u) << chart_title(c);  // glyphs and shapes, not an empty page
  }
  EXPECT_THROW(write_chart_svg(bars, (dir / "no/such/dir/x.svg").string(), 100, 100), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace explora::report
