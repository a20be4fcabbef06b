// Pictures of representative trials: per scenario, SLAM back end and strategy the finished trial
// closest to its group's median exploration time, drawn as a final-map thumbnail by the renderer,
// one video of the first of them (through ffmpeg, when it is installed), and an interactive viewer
// page of each (docs/viewer.md).
#pragma once

#include <string>
#include <vector>

#include "explora/report/aggregate.h"

namespace explora::report {

struct Picture {
  GroupKey key;           // the group the trial represents
  std::string trial_id;
  std::string source;     // its database
  double exploration_time_s = 0;
  std::string thumbnail;  // path relative to the report directory; empty when it could not be drawn
  std::string note;       // why there is no thumbnail
  std::string viewer;     // its viewer page relative to the report directory; empty when none
};

struct Video {
  std::string trial_id;
  std::string path;  // relative to the report directory; empty when none was made
  std::string note;  // why not
};

struct PictureOptions {
  bool thumbnails = true;
  bool video = true;
  bool viewer = true;  // a viewer page per representative trial, in viewer/ID/index.html
  int thumbnail_width = 640, thumbnail_height = 400;  // px
  int video_width = 640, video_height = 360;          // px, even
  int video_max_frames = 150;                         // recorded steps are subsampled to this many
  double video_fps = 15;
};

/// The representative trials: per (scenario, slam, planner) the team size with the most finished
/// trials (ties: the larger team), and in it the finished trial whose exploration time is closest
/// to the median (ties: the smaller trial id).
std::vector<Picture> choose_representatives(const Dataset& data, const std::vector<GroupAggregate>& groups);

/// Draws the thumbnails into dir/pictures/ (final frame, PNG), the video of pictures[0] (WebM,
/// VP9) and the viewer pages into dir/viewer/ID/. A trial the renderer cannot draw gets a note
/// instead of a picture.
Video draw_pictures(std::vector<Picture>& pictures, const std::string& dir, const PictureOptions& options = {});

}  // namespace explora::report
