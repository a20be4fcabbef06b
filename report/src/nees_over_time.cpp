#include "explora/report/nees_over_time.h"

#include <algorithm>

#include "explora/report/chi_square.h"

namespace explora::report {

namespace {

// the trial's latest step at or before t, or null when t lies outside its recorded steps
const NeesSample* sample_at(const std::vector<NeesSample>& steps, double t) {
  if (steps.empty() || t < steps.front().time || t > steps.back().time) return nullptr;
  const auto it = std::upper_bound(steps.begin(), steps.end(), t, [](double v, const NeesSample& s) { return v < s.time; });
  return &*(it - 1);
}

}  // namespace

NeesOverTime nees_over_time(const Dataset& data, const std::vector<std::size_t>& rows) {
  NeesOverTime out;
  double end = 0;
  for (std::size_t i : rows)
    if (!data.trials[i].nees_steps.empty()) end = std::max(end, data.trials[i].nees_steps.back().time);
  if (!(end > 0)) return out;
  for (int k = 0; k <= kNeesPoints; ++k) {
    const double t = k == kNeesPoints ? end : end * k / kNeesPoints;  // the last step exactly
    double sum = 0;
    int count = 0;
    for (std::size_t i : rows)
      if (const NeesSample* s = sample_at(data.trials[i].nees_steps, t)) {
        sum += s->nees;
        count += s->robots;
      }
    if (count == 0) continue;
    const Interval band = nees_band(count);
    out.time_s.push_back(t);
    out.mean.push_back(sum / count);
    out.low.push_back(band.low);
    out.high.push_back(band.high);
    out.count.push_back(count);
  }
  return out;
}

}  // namespace explora::report
