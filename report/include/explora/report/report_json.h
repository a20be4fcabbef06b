// report.json: every number of a report in machine-readable form (absent values are null), so
// nightly jobs and tests can read what the HTML and PDF show.
#pragma once

#include <nlohmann/json.hpp>

#include "explora/report/report.h"

namespace explora::report {

nlohmann::ordered_json report_to_json(const Report& report);

}  // namespace explora::report
