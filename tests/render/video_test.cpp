#include "explora/render/video.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "explora/error.h"
#include "explora/render/map_view.h"
#include "tiny_trial.h"

namespace explora::render {
namespace {

using namespace test_support;

std::string run_and_read(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen(command.c_str(), "r"), ::pclose);
  std::string out;
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p.get())) out += buf;
  return out;
}

// "key=value" lines of ffprobe's default writer
std::string field(const std::string& text, const std::string& key) {
  const auto at = text.find(key + "=");
  if (at == std::string::npos) return "";
  const auto start = at + key.size() + 1;
  return text.substr(start, text.find('\n', start) - start);
}

void check_video(const std::string& extension, const std::string& codec) {
  if (find_program("ffmpeg").empty() || find_program("ffprobe").empty())
    GTEST_SKIP() << "ffmpeg/ffprobe not on PATH: video not tested";
  const std::string db = temp_path("video_" + extension + ".db");
  write_tiny_trial(db);
  auto store = Store::open(db, OpenMode::kReadOnly);
  auto trial = TrialFrames::load(*store, kTinyTrialId);
  MapView view(*trial, default_style());
  const std::string path = temp_path("tiny." + extension);
  {
    VideoWriter video(path, 320, 240, 10.0);
    for (int i = 0; i < 12; ++i) {
      cairo_surface_t* image = view.render_image(trial->frame(i), 320, 240);
      video.add_frame(cairo_image_surface_get_data(image), cairo_image_surface_get_stride(image));
    }
    video.close();
    EXPECT_EQ(video.frames(), 12);
  }
  const std::string probe = run_and_read(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=codec_name,nb_read_frames,width,height "
      "-show_entries format=duration -of default=noprint_wrappers=1 '" + path + "'");
  EXPECT_EQ(field(probe, "codec_name"), codec) << probe;
  EXPECT_EQ(field(probe, "nb_read_frames"), "12") << probe;
  EXPECT_EQ(field(probe, "width"), "320");
  EXPECT_EQ(field(probe, "height"), "240");
  EXPECT_NEAR(std::stod(field(probe, "duration").empty() ? "0" : field(probe, "duration")), 1.2, 0.11) << probe;
  std::filesystem::remove(path);
  store.reset();
  remove_db(db);
}

TEST(Video, Mp4HasTheFramesAndDuration) { check_video("mp4", "h264"); }
TEST(Video, WebmHasTheFramesAndDuration) { check_video("webm", "vp9"); }

TEST(Video, OddSizesAndUnknownExtensionsAreInputErrors) {
  EXPECT_THROW(VideoWriter(temp_path("odd.mp4"), 321, 240, 10.0), InputError);
  EXPECT_THROW(video_codec_for("out.avi"), InputError);
  EXPECT_EQ(video_codec_for("a/b.webm"), VideoCodec::kVp9);
}

TEST(Video, FindProgramSearchesPath) {
  EXPECT_FALSE(find_program("sh").empty());
  EXPECT_TRUE(find_program("no-such-program-explora").empty());
}

}  // namespace
}  // namespace explora::render
