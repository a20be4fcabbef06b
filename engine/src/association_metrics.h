// The data-association figures of a trial (precision, recall, full-map refusals) summed from
// the step stats of its back end; the simulator's trials and the replays share them.
#pragma once

#include "explora/metrics.h"
#include "explora/slam.h"

namespace explora {

inline void add_association(TrialMetrics& m, const SlamStepStats& s) {
  m.association_true += s.true_matches;
  m.association_false += s.false_matches;
  m.association_missed += s.missed_matches;
  m.association_duplicates += s.duplicates;
  m.landmarks_rejected_full += s.capacity_rejected;
}

/// Precision true / (true + false) and recall true / (true + missed), where defined.
inline void finish_association(TrialMetrics& m) {
  if (m.association_true + m.association_false > 0)
    m.association_precision =
        static_cast<double>(m.association_true) / static_cast<double>(m.association_true + m.association_false);
  if (m.association_true + m.association_missed > 0)
    m.association_recall =
        static_cast<double>(m.association_true) / static_cast<double>(m.association_true + m.association_missed);
}

}  // namespace explora
