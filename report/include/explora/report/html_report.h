// The report as one HTML page: readable offline and without JavaScript, every text HTML-escaped,
// charts as <img> of the SVG files in charts/, pictures and the video from pictures/.
#pragma once

#include <string>

#include "explora/report/report.h"

namespace explora::report {

/// The page's HTML; the charts and pictures it names are written by write_report.
std::string html_report(const Report& report);

}  // namespace explora::report
