// The data a viewer page embeds: one recorded trial as a compact, versioned JSON document
// (docs/viewer.md lists every field). Read from the store through TrialFrames only.
#pragma once

#include <nlohmann/json.hpp>

#include "explora/render/style.h"
#include "explora/render/trial_frames.h"

namespace explora::render {

/// The format the page reads; it refuses any other. Raise it with any change a page of this
/// version would misread.
inline constexpr int kViewerFormatVersion = 1;

struct ViewerDataOptions {
  /// Keep every K-th recorded step (and the last); 1 keeps them all. The data says so.
  int every = 1;
};

/// The JSON document of one trial: what `trial` draws, plus the team steps (NEES) and events of
/// the store that TrialFrames does not keep. Lengths and angles are rounded to 1e-4 (0.1 mm,
/// 0.1 mrad), covariances to 4 significant digits. Throws InputError for every < 1.
nlohmann::json viewer_data(const TrialFrames& trial, const Style& style, const std::vector<StoredTeamStep>& team_steps,
                           const std::vector<StoredEvent>& events, const ViewerDataOptions& options = {});

}  // namespace explora::render
