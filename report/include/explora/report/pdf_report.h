// The report as a multi-page PDF (A4 landscape, Cairo's PDF surface): the same findings,
// tables and charts as the HTML page, charts as vector drawings, thumbnails embedded.
#pragma once

#include <string>
#include <vector>

#include "explora/report/report.h"

namespace explora::report {

/// Writes the PDF to `path`, reading the thumbnails from `dir`; returns the title printed at the
/// top of each page, in page order. Throws std::runtime_error naming the file when Cairo fails.
std::vector<std::string> write_pdf_report(const Report& report, const std::string& path, const std::string& dir);

}  // namespace explora::report
