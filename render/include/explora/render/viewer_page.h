// The interactive viewer of one recorded trial: a single offline HTML page (no network, works
// from file://) that embeds the trial as versioned JSON (viewer_data.h) and draws it on a canvas
// with the 2D renderer's palette and symbols (docs/viewer.md).
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "explora/render/style.h"
#include "explora/render/trial_frames.h"
#include "explora/render/viewer_data.h"
#include "explora/store.h"

namespace explora::render {

struct ViewerPageOptions {
  ViewerDataOptions data;
  Style style = default_style();
};

/// What write_viewer_page wrote.
struct ViewerPageInfo {
  std::string path;        // DIR/index.html
  std::size_t bytes = 0;   // its size
  int steps_recorded = 0;  // the trial's recorded steps
  int steps_kept = 0;      // those in the page (all unless decimated)
};

/// The page for a data document: the HTML with its script, style and the JSON inlined.
std::string viewer_html(const nlohmann::json& data);

/// Reads the trial from the store and writes DIR/index.html, creating DIR. Throws InputError
/// naming the database for an unknown trial or one without robot steps, std::runtime_error
/// naming the file it cannot write.
ViewerPageInfo write_viewer_page(const Store& store, const std::string& trial_id, const std::string& dir,
                                 const ViewerPageOptions& options = {});
/// The same for a trial already read from `store` (the report draws its pictures from it too).
ViewerPageInfo write_viewer_page(const Store& store, const TrialFrames& trial, const std::string& dir,
                                 const ViewerPageOptions& options = {});

}  // namespace explora::render
