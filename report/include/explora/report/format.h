// How numbers read in a report's sentences and tables: one place, so HTML, PDF and text agree.
#pragma once

#include <string>

#include "explora/report/aggregate.h"

namespace explora::report {

/// A metric value with its unit ("412 s", "0.083 m", "97.5%"); an en dash when absent (NaN).
std::string format_value(double value, const MetricInfo& metric);
/// The number alone, as format_value writes it, without the unit.
std::string format_number(double value, const MetricInfo& metric);
/// "p = 0.003", "p < 0.001".
std::string format_p(double p);
/// "3 robots", "1 robot".
std::string format_robots(int robots);
/// A fraction as a percentage with one decimal ("66.7%"); an en dash when NaN.
std::string format_percent(double fraction);

/// Text made safe for HTML element content and attribute values.
std::string html_escape(const std::string& text);

}  // namespace explora::report
