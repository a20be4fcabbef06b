#include "explora/render/video.h"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "explora/error.h"

extern char** environ;

namespace explora::render {

VideoCodec video_codec_for(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".mp4") return VideoCodec::kH264;
  if (ext == ".webm") return VideoCodec::kVp9;
  throw InputError({path, 0, 0}, "--video", path, "must end in .mp4 (H.264) or .webm (VP9)");
}

std::string find_program(const std::string& name) {
  const char* env = std::getenv("PATH");
  std::string path = env ? env : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find(':', start), path.size());
    const std::string dir = path.substr(start, end - start);
    if (!dir.empty()) {
      const std::string candidate = dir + "/" + name;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    start = end + 1;
  }
  return {};
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw InputError({path, 0, 0}, "--size", fmt::format("{}x{}", width, height), "a video needs an even width and height");
  const std::string ffmpeg = find_program("ffmpeg");
  if (ffmpeg.empty()) throw std::runtime_error(path + ": cannot make the video: the ffmpeg program is not on PATH");
  std::vector<std::string> args = {ffmpeg, "-y", "-hide_banner", "-loglevel", "error", "-nostats",
                                   "-f", "rawvideo", "-pix_fmt", "bgra", "-s", fmt::format("{}x{}", width, height),
                                   "-r", fmt::format("{}", fps), "-i", "-", "-an"};
  if (video_codec_for(path) == VideoCodec::kH264) {
    for (const char* a : {"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt", "yuv420p",
                          "-movflags", "+faststart"})
      args.emplace_back(a);
  } else {
    for (const char* a : {"-c:v", "libvpx-vp9", "-b:v", "0", "-crf", "34", "-deadline", "realtime",
                          "-cpu-used", "8", "-row-mt", "1", "-pix_fmt", "yuv420p"})
      args.emplace_back(a);
  }
  args.push_back(path);

  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw std::runtime_error(path + ": cannot create a pipe to ffmpeg: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[0]);
  if (rc != 0) {
    ::close(pipe_fds[1]);
    throw std::runtime_error(path + ": cannot start ffmpeg: " + std::strerror(rc));
  }
  fd_ = pipe_fds[1];
  // a dying ffmpeg must give a write error, not kill us
  previous_sigpipe_ = std::signal(SIGPIPE, SIG_IGN);
}

VideoWriter::~VideoWriter() {
  try {
    close();
  } catch (...) {
  }
}

void VideoWriter::add_frame(const unsigned char* bgra, int stride) {
  if (fd_ < 0) throw std::runtime_error(path_ + ": the video is already closed");
  for (int y = 0; y < height_; ++y) {
    const unsigned char* row = bgra + static_cast<std::size_t>(y) * stride;
    std::size_t left = static_cast<std::size_t>(width_) * 4;
    while (left > 0) {
      const ssize_t n = ::write(fd_, row, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error(path_ + ": ffmpeg stopped reading frames: " + std::strerror(errno));
      row += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  ++frames_;
}

void VideoWriter::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (pid_ <= 0) return;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  std::signal(SIGPIPE, previous_sigpipe_);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(path_ + ": ffmpeg failed (exit status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}

Progress::Progress(std::string label, int total, bool quiet)
    : label_(std::move(label)), total_(std::max(total, 1)), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}

void Progress::update(int done) {
  if (quiet_) return;
  const double f = std::min(1.0, static_cast<double>(done) / total_);
  if (tty_) {
    constexpr int kBar = 40;
    const int filled = static_cast<int>(f * kBar);
    if (filled == last_width_ && done != total_) return;
    last_width_ = filled;
    std::fprintf(stderr, "\r%s [%s%s] %3d%% %d/%d", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(kBar - filled, ' ').c_str(), static_cast<int>(100 * f), done, total_);
    std::fflush(stderr);
  } else {
    const int decile = static_cast<int>(10 * f);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %d%% (%d/%d)\n", label_.c_str(), 10 * decile, done, total_);
  }
}

void Progress::finish() {
  if (!quiet_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace explora::render
