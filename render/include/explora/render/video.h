// Videos: raw frames piped to the `ffmpeg` program (H.264 MP4 with libx264, or VP9 WebM). The
// library never links libav*: the Debian build is GPL (x264), and the program is optional.
#pragma once

#include <csignal>
#include <string>

#include <sys/types.h>

namespace explora::render {

enum class VideoCodec { kH264, kVp9 };
/// From the file name: .mp4 -> H.264, .webm -> VP9; throws InputError naming the file otherwise.
VideoCodec video_codec_for(const std::string& path);
/// The full path of a program found on PATH, or empty.
std::string find_program(const std::string& name);

/// One ffmpeg process writing one video file.
class VideoWriter {
 public:
  /// Starts ffmpeg. Frames are BGRA rows top-down (Cairo's ARGB32 on little-endian machines).
  /// Width and height must be even (yuv420p); throws InputError otherwise, and
  /// std::runtime_error when ffmpeg is not on PATH or cannot start.
  VideoWriter(const std::string& path, int width, int height, double fps);
  /// Closes the pipe and waits for ffmpeg when close() was not called (errors ignored).
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Sends one frame of width x height pixels, `stride` bytes per row.
  void add_frame(const unsigned char* bgra, int stride);
  /// Ends the stream and waits; throws std::runtime_error naming the file when ffmpeg failed.
  void close();
  int frames() const { return frames_; }

 private:
  std::string path_;
  int width_, height_;
  int fd_ = -1;
  pid_t pid_ = -1;
  int frames_ = 0;
  void (*previous_sigpipe_)(int) = SIG_DFL;
};

/// Progress of a long job on stderr: a bar redrawn in place on a terminal, else one line every
/// 10 % (or nothing when quiet).
class Progress {
 public:
  Progress(std::string label, int total, bool quiet = false);
  void update(int done);
  void finish();

 private:
  std::string label_;
  int total_;
  bool quiet_, tty_;
  int last_decile_ = -1;
  int last_width_ = -1;
};

}  // namespace explora::render
