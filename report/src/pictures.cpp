#include "explora/report/pictures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

#include "explora/render/map_view.h"
#include "explora/render/style.h"
#include "explora/render/trial_frames.h"
#include "explora/render/video.h"
#include "explora/render/viewer_page.h"
#include "explora/store.h"

namespace explora::report {

std::vector<Picture> choose_representatives(const Dataset& data, const std::vector<GroupAggregate>& groups) {
  std::map<std::tuple<std::string, std::string, std::string>, const GroupAggregate*> best;
  for (const GroupAggregate& g : groups) {
    if (g.finished == 0) continue;
    const GroupAggregate*& b = best[{g.key.scenario, g.key.slam, g.key.planner}];
    if (!b || g.finished > b->finished || (g.finished == b->finished && g.key.robots > b->key.robots)) b = &g;
  }
  std::vector<Picture> out;
  for (const auto& [key, g] : best) {
    const double median = g->exploration_time_s.median;
    const TrialRow* pick = nullptr;
    for (std::size_t i : g->finished_rows) {
      const TrialRow& t = data.trials[i];
      if (!pick) {
        pick = &t;
        continue;
      }
      const double d = std::fabs(t.exploration_time_s - median), dp = std::fabs(pick->exploration_time_s - median);
      if (d < dp || (d == dp && t.trial_id < pick->trial_id) || (std::isnan(dp) && !std::isnan(d))) pick = &t;
    }
    Picture p;
    p.key = g->key;
    p.trial_id = pick->trial_id;
    p.source = pick->source;
    p.exploration_time_s = pick->exploration_time_s;
    out.push_back(std::move(p));
  }
  return out;
}

Video draw_pictures(std::vector<Picture>& pictures, const std::string& dir, const PictureOptions& options) {
  Video video;
  std::filesystem::create_directories(std::filesystem::path(dir) / "pictures");
  const render::Style style = render::default_style();
  for (std::size_t i = 0; i < pictures.size(); ++i) {
    Picture& p = pictures[i];
    if (!options.thumbnails && !options.viewer && !(options.video && i == 0)) continue;
    try {
      const auto store = Store::open(p.source, OpenMode::kReadOnly);
      const auto frames = render::TrialFrames::load(*store, p.trial_id);
      render::MapView view(*frames, style);
      if (options.thumbnails) {
        const std::string name = fmt::format("pictures/map_{:02d}_{}.png", i + 1, p.trial_id);
        view.write(frames->frame(frames->last_step()), render::ImageFormat::kPng, (std::filesystem::path(dir) / name).string(),
                   options.thumbnail_width, options.thumbnail_height);
        p.thumbnail = name;
      }
      if (options.viewer) {
        const std::string name = fmt::format("viewer/{}/index.html", p.trial_id);
        render::write_viewer_page(*store, *frames, (std::filesystem::path(dir) / "viewer" / p.trial_id).string());
        p.viewer = name;
      }
      if (options.video && i == 0) {
        video.trial_id = p.trial_id;
        if (render::find_program("ffmpeg").empty()) {
          video.note = "no video: ffmpeg is not installed";
        } else {
          const std::string name = fmt::format("pictures/video_{}.webm", p.trial_id);
          const std::vector<int>& steps = frames->steps();
          const std::size_t stride = steps.size() / static_cast<std::size_t>(std::max(options.video_max_frames, 1)) + 1;
          render::VideoWriter writer((std::filesystem::path(dir) / name).string(), options.video_width & ~1,
                                     options.video_height & ~1, options.video_fps);
          for (std::size_t k = 0; k < steps.size(); ++k) {
            if (k % stride != 0 && k + 1 != steps.size()) continue;
            cairo_surface_t* image =
                view.render_image(frames->frame(steps[k]), options.video_width & ~1, options.video_height & ~1);
            writer.add_frame(cairo_image_surface_get_data(image), cairo_image_surface_get_stride(image));
          }
          writer.close();
          video.path = name;
        }
      }
    } catch (const std::exception& e) {
      // a trial recorded without a scenario or robot steps still belongs in the tables
      p.note = fmt::format("not drawn: {}", e.what());
      if (options.video && i == 0 && video.path.empty()) video.note = p.note;
    }
  }
  return video;
}

}  // namespace explora::report
