#include "explora/report/format.h"

#include <fmt/format.h>

#include <cmath>
#include <cstring>

namespace explora::report {

std::string format_number(double value, const MetricInfo& metric) {
  if (!std::isfinite(value)) return "\u2013";
  if (metric.percent) return fmt::format("{:.1f}", 100.0 * value);
  const double a = std::fabs(value);
  if (std::strcmp(metric.unit, "s") == 0) return a >= 100 ? fmt::format("{:.0f}", value) : fmt::format("{:.1f}", value);
  if (a >= 100) return fmt::format("{:.0f}", value);
  if (a >= 10) return fmt::format("{:.1f}", value);
  if (a >= 1) return fmt::format("{:.2f}", value);
  return fmt::format("{:.3f}", value);
}

std::string format_value(double value, const MetricInfo& metric) {
  const std::string number = format_number(value, metric);
  if (!std::isfinite(value)) return number;
  if (metric.percent) return number + "%";
  if (metric.unit[0] == '\0') return number;
  return number + " " + metric.unit;
}

std::string format_p(double p) {
  if (!std::isfinite(p)) return "p = \u2013";
  if (p < 0.001) return "p < 0.001";
  return fmt::format("p = {:.3f}", p);
}

std::string format_robots(int robots) { return fmt::format("{} robot{}", robots, robots == 1 ? "" : "s"); }

std::string format_percent(double fraction) {
  return std::isfinite(fraction) ? fmt::format("{:.1f}%", 100.0 * fraction) : "\u2013";
}

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace explora::report
