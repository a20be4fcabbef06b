// The report's charts, drawn with Cairo by one code path onto any surface: SVG files for the HTML
// page, vector drawings on the PDF pages. Each chart is plain data; draw_chart lays it out in a
// width x height rectangle of the cairo context's user space (px in SVG, pt in PDF).
#pragma once

#include <cairo.h>

#include <cmath>
#include <string>
#include <variant>
#include <vector>

namespace explora::report {

/// Grouped bars with whiskers: one bar per series in each category (the seed paper's Fig. 5 / 6:
/// categories are team sizes, series are strategies). NaN values are left out.
struct BarSeries {
  std::string name;
  std::vector<double> value, low, high;  // per category; low/high: whisker ends (95% CI)
};
struct BarChart {
  std::string title, x_label, y_label;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
};

/// Box plots (median, quartiles, whiskers to the furthest value within 1.5 IQR, outliers as dots).
struct BoxItem {
  std::string label;  // under the box
  int series = 0;     // colour
  std::vector<double> values;
};
struct BoxChart {
  std::string title, y_label;
  std::vector<std::string> series_names;
  std::vector<BoxItem> boxes;
};

/// Lines with a shaded band (explored fraction over time: median and interquartile range; pose
/// NEES over time: the mean and its chi-square band).
struct BandSeries {
  std::string name;
  std::vector<double> x, y, low, high;
};
struct BandChart {
  std::string title, x_label, y_label;
  std::vector<BandSeries> series;
  bool percent = false;  // y values are fractions shown as 0-100%
  bool log_y = false;    // logarithmic y axis (NEES spans decades); values <= 0 are left out
  double reference = NAN;       // a dashed horizontal line (the expected value) when finite
  std::string reference_label{};  // its legend entry
};

/// Points coloured by series with the Pareto front (lowest x and lowest y) drawn through them.
struct ScatterPoint {
  double x = 0, y = 0;
  int series = 0;
  std::string label;  // beside the point
};
struct ScatterChart {
  std::string title, x_label, y_label;
  std::vector<std::string> series_names;
  std::vector<ScatterPoint> points;
};

using Chart = std::variant<BarChart, BoxChart, BandChart, ScatterChart>;

/// Draws the chart over (0, 0, width, height) of cr's user space.
void draw_chart(cairo_t* cr, const Chart& chart, double width, double height);
/// Writes the chart as an SVG file; throws std::runtime_error naming the file when Cairo fails.
void write_chart_svg(const Chart& chart, const std::string& path, double width, double height);
/// Indices of the points on the Pareto front (no other point has both x and y as low or lower,
/// one of them strictly), ordered by x. Points with a NaN coordinate are never on it.
std::vector<std::size_t> pareto_front(const std::vector<ScatterPoint>& points);
/// The title of any chart.
const std::string& chart_title(const Chart& chart);

/// Series colour i (Okabe-Ito, cycled) as 0xRRGGBB.
unsigned series_colour(std::size_t i);

}  // namespace explora::report
