// The report's tables as rows of formatted text, made once so that the HTML page and the PDF show
// the same numbers in the same words.
#pragma once

#include <string>
#include <vector>

#include "explora/report/report.h"

namespace explora::report {

struct Table {
  std::string id;     // HTML anchor
  std::string title;
  std::string note;   // a sentence under the title; may be empty
  std::vector<std::string> header;
  std::vector<bool> numeric;  // per column: right-aligned
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> flagged;  // per row: highlighted (a change beyond the baseline's interval)
};

Table ranking_table(const Report& report);
Table exploration_table(const Report& report);
Table mapping_table(const Report& report);
/// Pose NEES and data association per group with a SLAM back end, the bounds a consistent
/// filter meets stated in the header; a map-full column only when some trial hit the cap.
Table consistency_table(const Report& report);
Table tests_table(const Report& report);
Table baseline_table(const Report& report);  // empty rows without a baseline
Table failed_table(const Report& report);    // the failed trials with their reasons

/// One sentence of the findings, under its section ("small, SLAM none").
struct Finding {
  std::string section, sentence;
  bool clear = false;  // a significant difference
};
/// The findings: significant comparisons first, then the others, each list in report order.
std::vector<Finding> findings(const Report& report);

/// Paragraphs defining every number of the report (overlap, intervals, tests, thresholds).
std::vector<std::string> method_notes(const Report& report);

}  // namespace explora::report
