#include "explora/report/charts.h"

#include <cairo-svg.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <stdexcept>

#include "explora/report/statistics.h"

namespace explora::report {

namespace {

constexpr const char* kChartFont = "DejaVu Sans";  // fonts-dejavu-core, as the renderer
constexpr unsigned kPalette[] = {0x0072b2, 0xe69f00, 0x009e73, 0xd55e00, 0xcc79a7, 0x56b4e9, 0xf0e442, 0x000000};

void set_rgb(cairo_t* cr, unsigned c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, ((c >> 16) & 0xff) / 255.0, ((c >> 8) & 0xff) / 255.0, (c & 0xff) / 255.0, alpha);
}

double text_width(cairo_t* cr, const std::string& s, double size, bool bold = false) {
  cairo_select_font_face(cr, kChartFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// text anchored at (x, y): ax 0 left / 0.5 centre / 1 right; ay 0 top / 0.5 middle / 1 baseline
void text(cairo_t* cr, double x, double y, const std::string& s, double size, double ax, double ay, bool bold = false,
          double angle = 0) {
  const double w = text_width(cr, s, size, bold);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  // cap height is about 0.72 of the ascent: centre on it for ay = 0.5
  cairo_move_to(cr, -ax * w, 0.72 * fe.ascent * (1.0 - ay) + (ay == 0.0 ? 0.28 * fe.ascent : 0.0));
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

struct Axis {
  double lo = 0, hi = 1;  // on a log axis: log10 of the ends
  std::vector<double> ticks;  // in data units
  bool log = false;
};

// ticks at 1, 2 or 5 times a power of ten, about five of them, covering [lo, hi]
Axis nice_axis(double lo, double hi, bool include_zero) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (include_zero) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
  if (hi - lo <= 0) {
    const double pad = lo == 0 ? 1.0 : std::fabs(lo) * 0.1;
    lo -= pad, hi += pad;
  }
  const double raw = (hi - lo) / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / p;
  const double step = (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
  Axis a;
  a.lo = std::floor(lo / step + 1e-9) * step;
  a.hi = std::ceil(hi / step - 1e-9) * step;
  for (double t = a.lo; t <= a.hi + step * 1e-6; t += step) a.ticks.push_back(std::fabs(t) < step * 1e-9 ? 0.0 : t);
  return a;
}

// a log10 axis over [lo, hi] (both > 0): whole decades, with 2 and 5 between them when the
// range spans at most two decades
Axis log_axis(double lo, double hi) {
  if (!(lo > 0) || !std::isfinite(hi) || !(hi >= lo)) lo = 1, hi = 10;
  Axis a;
  a.log = true;
  a.lo = std::floor(std::log10(lo) + 1e-9);
  a.hi = std::max(a.lo + 1, std::ceil(std::log10(hi) - 1e-9));
  const bool fine = a.hi - a.lo <= 2;
  for (double e = a.lo; e <= a.hi + 1e-9; ++e)
    for (double m : fine ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
      const double t = m * std::pow(10.0, e);
      if (std::log10(t) <= a.hi + 1e-9) a.ticks.push_back(t);
    }
  return a;
}

std::string tick_label(double v, const Axis& a, bool percent) {
  if (a.log) return fmt::format("{:g}", v);
  const double step = a.ticks.size() > 1 ? a.ticks[1] - a.ticks[0] : 1.0;
  const double shown = percent ? 100.0 * v : v;
  const double shown_step = percent ? 100.0 * step : step;
  const int decimals = shown_step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(shown_step) - 1e-9));
  return fmt::format("{:.{}f}{}", shown, decimals, percent ? "%" : "");
}

// the plot rectangle inside a chart, and the frame around it (title, legend, axes)
struct Plot {
  double x = 0, y = 0, w = 0, h = 0;
  Axis ax, ay;
  double px(double v) const { return x + (v - ax.lo) / (ax.hi - ax.lo) * w; }
  double py(double v) const {
    const double u = ay.log ? std::log10(v) : v;
    return y + h - (u - ay.lo) / (ay.hi - ay.lo) * h;
  }
  // a y value this plot can place (log axes have no place for values <= 0)
  bool shows_y(double v) const { return std::isfinite(v) && (!ay.log || v > 0); }
};

struct LegendEntry {
  std::string name;
  unsigned colour;
  bool dashed = false;
};

Plot frame(cairo_t* cr, double width, double height, const std::string& title, const std::vector<LegendEntry>& legend,
           double bottom) {
  set_rgb(cr, 0xffffff);
  cairo_rectangle(cr, 0, 0, width, height);
  cairo_fill(cr);
  set_rgb(cr, 0x111111);
  text(cr, width / 2, 10, title, 15, 0.5, 0, true);
  double legend_w = 0;
  for (const auto& e : legend) legend_w = std::max(legend_w, text_width(cr, e.name, 11) + 30);
  legend_w = std::min(legend_w, width * 0.3);
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const double lx = width - legend_w, ly = 48 + 18.0 * static_cast<double>(i);
    set_rgb(cr, legend[i].colour);
    if (legend[i].dashed) {
      const double dash = 4;
      cairo_set_dash(cr, &dash, 1, 0);
      cairo_set_line_width(cr, 1.5);
      cairo_move_to(cr, lx, ly + 6);
      cairo_line_to(cr, lx + 16, ly + 6);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    } else {
      cairo_rectangle(cr, lx, ly, 16, 12);
      cairo_fill(cr);
    }
    set_rgb(cr, 0x111111);
    text(cr, lx + 22, ly + 6, legend[i].name, 11, 0, 0.5);
  }
  Plot p;
  p.x = 70;
  p.y = 40;
  p.w = std::max(50.0, width - p.x - legend_w - 20);
  p.h = std::max(50.0, height - p.y - bottom);
  return p;
}

void axes(cairo_t* cr, const Plot& p, const std::string& y_label, const std::string& x_label, bool y_percent,
          bool x_ticks, bool x_percent = false) {
  cairo_set_line_width(cr, 0.6);
  for (double t : p.ay.ticks) {
    set_rgb(cr, 0xdddddd);
    cairo_move_to(cr, p.x, p.py(t));
    cairo_line_to(cr, p.x + p.w, p.py(t));
    cairo_stroke(cr);
    set_rgb(cr, 0x333333);
    text(cr, p.x - 6, p.py(t), tick_label(t, p.ay, y_percent), 10, 1, 0.5);
  }
  if (x_ticks)
    for (double t : p.ax.ticks) {
      set_rgb(cr, 0x333333);
      text(cr, p.px(t), p.y + p.h + 6, tick_label(t, p.ax, x_percent), 10, 0.5, 0);
    }
  set_rgb(cr, 0x333333);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, p.x, p.y);
  cairo_line_to(cr, p.x, p.y + p.h);
  cairo_line_to(cr, p.x + p.w, p.y + p.h);
  cairo_stroke(cr);
  text(cr, 16, p.y + p.h / 2, y_label, 11, 0.5, 0.5, false, -M_PI / 2);
  if (!x_label.empty()) text(cr, p.x + p.w / 2, p.y + p.h + 26, x_label, 11, 0.5, 0);
}

std::vector<LegendEntry> legend_of(const std::vector<std::string>& names) {
  std::vector<LegendEntry> out;
  for (std::size_t i = 0; i < names.size(); ++i) out.push_back({names[i], series_colour(i)});
  return out;
}

void draw(cairo_t* cr, const BarChart& c, double width, double height) {
  std::vector<std::string> names;
  for (const auto& s : c.series) names.push_back(s.name);
  Plot p = frame(cr, width, height, c.title, legend_of(names), 50);
  double top = 0;
  for (const auto& s : c.series)
    for (std::size_t k = 0; k < s.value.size(); ++k) {
      if (std::isfinite(s.value[k])) top = std::max(top, s.value[k]);
      if (k < s.high.size() && std::isfinite(s.high[k])) top = std::max(top, s.high[k]);
    }
  p.ay = nice_axis(0, top > 0 ? top * 1.05 : 1.0, true);
  p.ax = {0, 1, {}};
  axes(cr, p, c.y_label, c.x_label, false, false);
  const double nc = std::max<double>(1.0, static_cast<double>(c.categories.size()));
  const double slot = p.w / nc, group = 0.8 * slot;
  const double bar = group / std::max<double>(1.0, static_cast<double>(c.series.size()));
  for (std::size_t k = 0; k < c.categories.size(); ++k) {
    const double x0 = p.x + slot * static_cast<double>(k) + (slot - group) / 2;
    set_rgb(cr, 0x333333);
    text(cr, p.x + slot * (static_cast<double>(k) + 0.5), p.y + p.h + 6, c.categories[k], 10, 0.5, 0);
    for (std::size_t s = 0; s < c.series.size(); ++s) {
      const BarSeries& series = c.series[s];
      if (k >= series.value.size() || !std::isfinite(series.value[k])) continue;
      const double bx = x0 + bar * static_cast<double>(s);
      set_rgb(cr, series_colour(s));
      cairo_rectangle(cr, bx + 1, p.py(series.value[k]), bar - 2, p.py(0) - p.py(series.value[k]));
      cairo_fill(cr);
      if (k < series.low.size() && std::isfinite(series.low[k]) && std::isfinite(series.high[k])) {
        const double cx = bx + bar / 2, cap = std::min(6.0, bar / 4);
        // inside the plot area whatever the interval: never through the axis or its label
        cairo_save(cr);
        cairo_rectangle(cr, p.x, p.y, p.w, p.h);
        cairo_clip(cr);
        set_rgb(cr, 0x111111);
        cairo_set_line_width(cr, 1.2);
        cairo_move_to(cr, cx, p.py(series.low[k]));
        cairo_line_to(cr, cx, p.py(series.high[k]));
        cairo_move_to(cr, cx - cap, p.py(series.low[k]));
        cairo_line_to(cr, cx + cap, p.py(series.low[k]));
        cairo_move_to(cr, cx - cap, p.py(series.high[k]));
        cairo_line_to(cr, cx + cap, p.py(series.high[k]));
        cairo_stroke(cr);
        cairo_restore(cr);
      }
    }
  }
}

void draw(cairo_t* cr, const BoxChart& c, double width, double height) {
  double label_w = 0;
  for (const auto& b : c.boxes) label_w = std::max(label_w, text_width(cr, b.label, 10));
  Plot p = frame(cr, width, height, c.title, legend_of(c.series_names), 40);
  const double n = std::max<double>(1.0, static_cast<double>(c.boxes.size()));
  const bool rotate = label_w > p.w / n - 4;
  if (rotate) p.h = std::max(50.0, p.h - std::min(label_w * 0.71, 90.0));
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& b : c.boxes)
    for (double v : b.values)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi >= lo)) lo = 0, hi = 1;
  const double pad = (hi - lo) * 0.05;
  p.ay = nice_axis(lo - pad, hi + pad, false);
  p.ax = {0, 1, {}};
  axes(cr, p, c.y_label, "", false, false);
  const double slot = p.w / n;
  for (std::size_t i = 0; i < c.boxes.size(); ++i) {
    const BoxItem& b = c.boxes[i];
    const double cx = p.x + slot * (static_cast<double>(i) + 0.5), half = 0.3 * slot;
    set_rgb(cr, 0x333333);
    if (rotate)
      text(cr, cx, p.y + p.h + 8, b.label, 10, 1, 0.5, false, -M_PI / 4);
    else
      text(cr, cx, p.y + p.h + 6, b.label, 10, 0.5, 0);
    std::vector<double> v;
    for (double x : b.values)
      if (std::isfinite(x)) v.push_back(x);
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    const double q1 = quantile_sorted(v, 0.25), med = quantile_sorted(v, 0.5), q3 = quantile_sorted(v, 0.75);
    const double fence_lo = q1 - 1.5 * (q3 - q1), fence_hi = q3 + 1.5 * (q3 - q1);
    double w_lo = q1, w_hi = q3;
    for (double x : v)
      if (x >= fence_lo) {
        w_lo = x;
        break;
      }
    for (auto it = v.rbegin(); it != v.rend(); ++it)
      if (*it <= fence_hi) {
        w_hi = *it;
        break;
      }
    const unsigned colour = series_colour(static_cast<std::size_t>(b.series));
    set_rgb(cr, colour, 0.35);
    cairo_rectangle(cr, cx - half, p.py(q3), 2 * half, p.py(q1) - p.py(q3));
    cairo_fill_preserve(cr);
    set_rgb(cr, colour);
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
    cairo_move_to(cr, cx, p.py(q3));
    cairo_line_to(cr, cx, p.py(w_hi));
    cairo_move_to(cr, cx, p.py(q1));
    cairo_line_to(cr, cx, p.py(w_lo));
    cairo_move_to(cr, cx - half / 2, p.py(w_hi));
    cairo_line_to(cr, cx + half / 2, p.py(w_hi));
    cairo_move_to(cr, cx - half / 2, p.py(w_lo));
    cairo_line_to(cr, cx + half / 2, p.py(w_lo));
    cairo_stroke(cr);
    set_rgb(cr, 0x111111);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, cx - half, p.py(med));
    cairo_line_to(cr, cx + half, p.py(med));
    cairo_stroke(cr);
    set_rgb(cr, colour);
    for (double x : v)
      if (x < w_lo || x > w_hi) {
        cairo_new_sub_path(cr);  // no line in from the current point a label left
        cairo_arc(cr, cx, p.py(x), 2.5, 0, 2 * M_PI);
        cairo_fill(cr);
      }
  }
}

void draw(cairo_t* cr, const BandChart& c, double width, double height) {
  std::vector<std::string> names;
  for (const auto& s : c.series) names.push_back(s.name);
  std::vector<LegendEntry> legend = legend_of(names);
  const bool has_reference = std::isfinite(c.reference) && (!c.log_y || c.reference > 0);
  if (has_reference) legend.push_back({c.reference_label, 0x111111, true});
  Plot p = frame(cr, width, height, c.title, legend, 50);
  double x_hi = 0, y_lo = INFINITY, y_hi = -INFINITY;
  auto extend_y = [&](double v) {
    if (std::isfinite(v) && (!c.log_y || v > 0)) y_lo = std::min(y_lo, v), y_hi = std::max(y_hi, v);
  };
  for (const auto& s : c.series)
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      x_hi = std::max(x_hi, s.x[k]);
      for (double v : {s.y[k], s.low[k], s.high[k]}) extend_y(v);
    }
  if (has_reference) extend_y(c.reference);
  p.ax = nice_axis(0, x_hi > 0 ? x_hi : 1.0, true);
  p.ay = c.percent ? nice_axis(0, 1, true) : c.log_y ? log_axis(y_lo, y_hi) : nice_axis(y_lo, y_hi, false);
  axes(cr, p, c.y_label, c.x_label, c.percent, true);
  for (std::size_t s = 0; s < c.series.size(); ++s) {
    const BandSeries& b = c.series[s];
    if (b.x.empty()) continue;
    set_rgb(cr, series_colour(s), 0.18);
    bool open = false;
    for (std::size_t k = 0; k < b.x.size(); ++k) {
      if (!p.shows_y(b.high[k])) continue;
      open ? cairo_line_to(cr, p.px(b.x[k]), p.py(b.high[k])) : cairo_move_to(cr, p.px(b.x[k]), p.py(b.high[k]));
      open = true;
    }
    for (std::size_t k = b.x.size(); k-- > 0;)
      if (p.shows_y(b.low[k])) cairo_line_to(cr, p.px(b.x[k]), p.py(b.low[k]));
    cairo_close_path(cr);
    cairo_fill(cr);
    set_rgb(cr, series_colour(s));
    cairo_set_line_width(cr, 2.0);
    open = false;
    for (std::size_t k = 0; k < b.x.size(); ++k) {
      if (!p.shows_y(b.y[k])) continue;
      open ? cairo_line_to(cr, p.px(b.x[k]), p.py(b.y[k])) : cairo_move_to(cr, p.px(b.x[k]), p.py(b.y[k]));
      open = true;
    }
    cairo_stroke(cr);
  }
  if (has_reference) {
    set_rgb(cr, 0x111111);
    cairo_set_line_width(cr, 1.5);
    const double dash = 4;
    cairo_set_dash(cr, &dash, 1, 0);
    cairo_move_to(cr, p.x, p.py(c.reference));
    cairo_line_to(cr, p.x + p.w, p.py(c.reference));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

void draw(cairo_t* cr, const ScatterChart& c, double width, double height) {
  std::vector<LegendEntry> legend = legend_of(c.series_names);
  legend.push_back({"Pareto front", 0x111111, true});
  Plot p = frame(cr, width, height, c.title, legend, 50);
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const auto& pt : c.points) {
    if (!std::isfinite(pt.x) || !std::isfinite(pt.y)) continue;
    x_lo = std::min(x_lo, pt.x), x_hi = std::max(x_hi, pt.x), y_lo = std::min(y_lo, pt.y), y_hi = std::max(y_hi, pt.y);
  }
  if (!(x_hi >= x_lo)) x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  const double px_pad = (x_hi - x_lo) * 0.08, py_pad = (y_hi - y_lo) * 0.08;
  p.ax = nice_axis(x_lo - px_pad, x_hi + px_pad, false);
  p.ay = nice_axis(y_lo - py_pad, y_hi + py_pad, false);
  axes(cr, p, c.y_label, c.x_label, false, true);
  const std::vector<std::size_t> front = pareto_front(c.points);
  set_rgb(cr, 0x111111);
  cairo_set_line_width(cr, 1.5);
  const double dash = 5;
  cairo_set_dash(cr, &dash, 1, 0);
  for (std::size_t i = 0; i < front.size(); ++i) {
    const auto& pt = c.points[front[i]];
    i == 0 ? cairo_move_to(cr, p.px(pt.x), p.py(pt.y)) : cairo_line_to(cr, p.px(pt.x), p.py(pt.y));
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  for (const auto& pt : c.points) {
    if (!std::isfinite(pt.x) || !std::isfinite(pt.y)) continue;
    set_rgb(cr, series_colour(static_cast<std::size_t>(pt.series)));
    cairo_new_sub_path(cr);  // no line in from the current point a label left
    cairo_arc(cr, p.px(pt.x), p.py(pt.y), 4.5, 0, 2 * M_PI);
    cairo_fill(cr);
    set_rgb(cr, 0x333333);
    text(cr, p.px(pt.x) + 7, p.py(pt.y), pt.label, 9, 0, 0.5);
  }
  set_rgb(cr, 0x111111);
  cairo_set_line_width(cr, 1.2);
  for (std::size_t i : front) {
    cairo_new_sub_path(cr);  // no line in from the current point a label left
    cairo_arc(cr, p.px(c.points[i].x), p.py(c.points[i].y), 7, 0, 2 * M_PI);
    cairo_stroke(cr);
  }
}

}  // namespace

unsigned series_colour(std::size_t i) { return kPalette[i % std::size(kPalette)]; }

const std::string& chart_title(const Chart& chart) {
  return std::visit([](const auto& c) -> const std::string& { return c.title; }, chart);
}

std::vector<std::size_t> pareto_front(const std::vector<ScatterPoint>& points) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (std::isfinite(points[i].x) && std::isfinite(points[i].y)) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return points[a].x < points[b].x || (points[a].x == points[b].x && points[a].y < points[b].y);
  });
  // sweep by increasing x: a point is on the front when its y is below every y seen so far
  std::vector<std::size_t> front;
  double best_y = INFINITY;
  for (std::size_t i : order)
    if (points[i].y < best_y) {
      front.push_back(i);
      best_y = points[i].y;
    }
  return front;
}

void draw_chart(cairo_t* cr, const Chart& chart, double width, double height) {
  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, width, height);
  cairo_clip(cr);
  std::visit([&](const auto& c) { draw(cr, c, width, height); }, chart);
  cairo_restore(cr);
}

void write_chart_svg(const Chart& chart, const std::string& path, double width, double height) {
  cairo_surface_t* surface = cairo_svg_surface_create(path.c_str(), width, height);
  cairo_t* cr = cairo_create(surface);
  draw_chart(cr, chart, width, height);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(path + ": cannot write SVG: " + cairo_status_to_string(status));
}

}  // namespace explora::report
