#include "explora/render/viewer_page.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "explora/render/trial_frames.h"
#include "viewer_assets.h"

namespace explora::render {

namespace {

// fills the placeholders of page.html in their order in the page, each searched after the text
// filled before it, so that a scenario name holding a placeholder's text changes nothing; a
// missing one is a build mistake
void fill(std::string& page, std::size_t& from, const std::string& placeholder, const std::string& text) {
  const std::size_t at = page.find(placeholder, from);
  if (at == std::string::npos) throw std::logic_error("viewer page.html lacks the placeholder " + placeholder);
  page.replace(at, placeholder.size(), text);
  from = at + text.size();
}

// JSON inside <script>: "</" would end the element early and "<!--" would open a comment;
// "\/" and "\u003c" mean the same characters to JSON.parse
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    if (json[i] == '<') out += "\\u003c";
    else out += json[i];
  }
  return out;
}

}  // namespace

std::string viewer_html(const nlohmann::json& data) {
  std::string page = assets::page_html;
  std::size_t from = 0;
  std::string title = data["trial"]["scenario"].get<std::string>() + " · " + data["trial"]["planner"].get<std::string>() +
                      " · trial " + data["trial"]["id"].get<std::string>();
  std::string escaped;
  for (char c : title) {
    if (c == '<') escaped += "&lt;";
    else if (c == '&') escaped += "&amp;";
    else escaped += c;
  }
  fill(page, from, "EXPLORA_VIEWER_TITLE", escaped);
  fill(page, from, "/*EXPLORA_VIEWER_CSS*/", assets::viewer_css);
  // the data before the script, so that the script finds it in the DOM
  fill(page, from, "EXPLORA_VIEWER_DATA", script_safe(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)));
  fill(page, from, "/*EXPLORA_VIEWER_JS*/", assets::viewer_js);
  return page;
}

ViewerPageInfo write_viewer_page(const Store& store, const std::string& trial_id, const std::string& dir,
                                 const ViewerPageOptions& options) {
  return write_viewer_page(store, *TrialFrames::load(store, trial_id), dir, options);
}

ViewerPageInfo write_viewer_page(const Store& store, const TrialFrames& trial, const std::string& dir,
                                 const ViewerPageOptions& options) {
  const std::string& id = trial.trial().trial_id;
  const nlohmann::json data = viewer_data(trial, options.style, store.team_steps(id), store.events(id), options.data);
  const std::string page = viewer_html(data);
  std::filesystem::create_directories(dir);
  ViewerPageInfo info;
  info.path = (std::filesystem::path(dir) / "index.html").string();
  std::ofstream out(info.path, std::ios::binary);
  out.write(page.data(), static_cast<std::streamsize>(page.size()));
  out.close();
  if (!out) throw std::runtime_error(info.path + ": cannot write the viewer page");
  info.bytes = page.size();
  info.steps_recorded = data["steps"]["recorded"].get<int>();
  info.steps_kept = data["steps"]["kept"].get<int>();
  return info;
}

}  // namespace explora::render
