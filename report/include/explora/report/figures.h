// Which charts a report shows, built from the aggregates: per scenario and SLAM back end the
// exploration time against team size (the seed paper's Fig. 5), the map error likewise (Fig. 6,
// when there are map errors), box plots of exploration time, time against error with the Pareto
// front, and per team size the explored fraction over time and, with a SLAM back end, the pose
// NEES over time with its chi-square band (nees_over_time.h).
#pragma once

#include <string>
#include <vector>

#include "explora/report/aggregate.h"
#include "explora/report/charts.h"

namespace explora::report {

struct Figure {
  std::string id;       // file stem, unique, [a-z0-9_-]: "fig01_time_small_none"
  std::string section;  // "small, SLAM none"
  std::string caption;  // one sentence saying what is drawn
  Chart chart;
};

/// Chart size in the HTML page (SVG px) and on a PDF page (scaled to fit).
inline constexpr double kChartWidth = 900, kChartHeight = 480;

std::vector<Figure> make_figures(const Dataset& data, const std::vector<GroupAggregate>& groups);

}  // namespace explora::report
