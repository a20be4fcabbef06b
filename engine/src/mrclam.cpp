#include "explora/mrclam.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "explora/error.h"
#include "explora/rng.h"
#include "explora/validator.h"
#include "text_file.h"

extern char** environ;

namespace explora {
namespace {

// one data line split into numbers, with the 1-based column of each for error messages
struct Line {
  int number = 0;
  std::vector<double> values;
  std::vector<int> columns;
};

// calls f(Line) for each data line; every field must be a number and there must be `fields` of them
template <class F> void for_each_line(const std::string& text, const std::string& path, int fields, F&& f) {
  Line line;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++line.number;
    const std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    line.values.clear();
    line.columns.clear();
    std::size_t i = 0;
    while (i < row.size() && (row[i] == ' ' || row[i] == '\t' || row[i] == '\r')) ++i;
    if (i == row.size() || row[i] == '#') continue;
    while (i < row.size()) {
      const std::size_t start = i;
      while (i < row.size() && row[i] != ' ' && row[i] != '\t' && row[i] != '\r') ++i;
      const std::string token = row.substr(start, i - start);
      const int column = static_cast<int>(start) + 1;
      char* stop = nullptr;
      errno = 0;
      const double v = std::strtod(token.c_str(), &stop);
      if (stop != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(v))
        throw InputError({path, line.number, column}, "field " + std::to_string(line.values.size() + 1), token,
                         "must be a finite number");
      line.values.push_back(v);
      line.columns.push_back(column);
      while (i < row.size() && (row[i] == ' ' || row[i] == '\t' || row[i] == '\r')) ++i;
    }
    if (static_cast<int>(line.values.size()) != fields)
      throw InputError({path, line.number, 1}, "fields", std::to_string(line.values.size()),
                       "a data line must have " + std::to_string(fields) + " fields");
    f(line);
  }
}

int as_int(const Line& line, int field, const std::string& path) {
  const double v = line.values[field];
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw InputError({path, line.number, line.columns[field]}, "field " + std::to_string(field + 1),
                     Validator::str(v), "must be an integer");
  return static_cast<int>(v);
}

// times must not go backwards: the replay walks each stream once
void check_time(const Line& line, double previous, const std::string& path) {
  if (line.values[0] < previous)
    throw InputError({path, line.number, line.columns[0]}, "time", Validator::str(line.values[0]),
                     "must not be earlier than the line before");
}

// `xz -dc -- path` with its output read through a pipe (no shell, no temporary file)
std::string read_xz(const std::string& path) {
  int fd[2];
  if (pipe(fd) != 0) throw InputError({path, 0, 0}, std::string("cannot make a pipe for xz: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fd[0]);
  posix_spawn_file_actions_addclose(&actions, fd[1]);
  std::string arg0 = "xz", arg1 = "-dc", arg2 = "--", arg3 = path;
  char* argv[] = {arg0.data(), arg1.data(), arg2.data(), arg3.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "xz", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fd[1]);
  if (spawned != 0) {
    close(fd[0]);
    throw InputError({path, 0, 0}, std::string("cannot run xz (install xz-utils): ") + std::strerror(spawned));
  }
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const ssize_t got = read(fd[0], buf, sizeof buf);
    if (got > 0) {
      out.append(buf, static_cast<std::size_t>(got));
    } else if (got == 0 || errno != EINTR) {
      break;
    }
  }
  close(fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError({path, 0, 0}, "xz could not decompress the file");
  return out;
}

}  // namespace

std::map<int, int> parse_mrclam_barcodes(const std::string& text, const std::string& path) {
  std::map<int, int> out;
  for_each_line(text, path, 2, [&](const Line& l) {
    const int subject = as_int(l, 0, path), barcode = as_int(l, 1, path);
    if (!out.emplace(barcode, subject).second)
      throw InputError({path, l.number, l.columns[1]}, "barcode", std::to_string(barcode), "must be unique");
  });
  return out;
}

std::vector<MrclamLandmark> parse_mrclam_landmarks(const std::string& text, const std::string& path) {
  std::vector<MrclamLandmark> out;
  for_each_line(text, path, 5, [&](const Line& l) {
    MrclamLandmark m;
    m.subject = as_int(l, 0, path);
    if (m.subject < kMrclamFirstLandmarkSubject)
      throw InputError({path, l.number, l.columns[0]}, "subject", std::to_string(m.subject),
                       "landmark subjects start at " + std::to_string(kMrclamFirstLandmarkSubject));
    for (const auto& o : out)
      if (o.subject == m.subject)
        throw InputError({path, l.number, l.columns[0]}, "subject", std::to_string(m.subject), "must be unique");
    m.position = {l.values[1], l.values[2]};
    m.stddev = {l.values[3], l.values[4]};
    out.push_back(m);
  });
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.subject < b.subject; });
  return out;
}

std::vector<MrclamOdometry> parse_mrclam_odometry(const std::string& text, const std::string& path) {
  std::vector<MrclamOdometry> out;
  for_each_line(text, path, 3, [&](const Line& l) {
    check_time(l, out.empty() ? -INFINITY : out.back().time, path);
    out.push_back({l.values[0], l.values[1], l.values[2]});
  });
  return out;
}

std::vector<MrclamPose> parse_mrclam_ground_truth(const std::string& text, const std::string& path) {
  std::vector<MrclamPose> out;
  for_each_line(text, path, 4, [&](const Line& l) {
    check_time(l, out.empty() ? -INFINITY : out.back().time, path);
    out.push_back({l.values[0], {l.values[1], l.values[2], wrap_angle(l.values[3])}});
  });
  return out;
}

void parse_mrclam_measurements(const std::string& text, const std::string& path,
                               const std::map<int, int>& barcode_to_subject, MrclamRobot& robot) {
  double previous = -INFINITY;
  for_each_line(text, path, 4, [&](const Line& l) {
    check_time(l, previous, path);
    previous = l.values[0];
    ++robot.measurement_lines;
    const auto it = barcode_to_subject.find(as_int(l, 1, path));
    if (it == barcode_to_subject.end()) {
      ++robot.unknown_barcodes;
    } else if (it->second < kMrclamFirstLandmarkSubject) {
      ++robot.robot_sightings;
    } else {
      robot.measurements.push_back({l.values[0], it->second, l.values[2], l.values[3]});
    }
  });
}

std::string read_mrclam_file(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::exists(path)) return read_text_file(path);
  if (fs::exists(path + ".xz")) return read_xz(path + ".xz");
  throw InputError({path, 0, 0}, "no such file (nor " + fs::path(path).filename().string() + ".xz)");
}

MrclamDataset load_mrclam(const std::string& dir, int robots) {
  assert(robots >= 1 && robots <= kMrclamRobots);
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw InputError({dir, 0, 0}, "not a directory (expected an MRCLAM dataset)");
  auto file = [&](const std::string& name) { return (fs::path(dir) / name).string(); };
  std::uint64_t hash = fnv1a64(nullptr, 0);
  // the text of one file, folded into the dataset's content hash
  auto read = [&](const std::string& path) {
    std::string text = read_mrclam_file(path);
    hash = fnv1a64(text.data(), text.size(), hash);
    return text;
  };
  MrclamDataset d;
  d.dir = dir;
  d.barcode_to_subject = parse_mrclam_barcodes(read(file("Barcodes.dat")), file("Barcodes.dat"));
  d.landmarks = parse_mrclam_landmarks(read(file("Landmark_Groundtruth.dat")), file("Landmark_Groundtruth.dat"));
  d.robots.resize(robots);
  for (int r = 0; r < robots; ++r) {
    const std::string stem = "Robot" + std::to_string(r + 1) + "_";
    MrclamRobot& robot = d.robots[r];
    robot.odometry = parse_mrclam_odometry(read(file(stem + "Odometry.dat")), file(stem + "Odometry.dat"));
    robot.ground_truth = parse_mrclam_ground_truth(read(file(stem + "Groundtruth.dat")), file(stem + "Groundtruth.dat"));
    parse_mrclam_measurements(read(file(stem + "Measurement.dat")), file(stem + "Measurement.dat"), d.barcode_to_subject,
                              robot);
    if (robot.ground_truth.empty())
      throw InputError({file(stem + "Groundtruth.dat"), 0, 0}, "has no data lines");
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash));
  d.content_hash = buf;
  return d;
}

Pose2 interpolate_pose(const std::vector<MrclamPose>& track, double time) {
  assert(!track.empty());
  if (time <= track.front().time) return track.front().pose;
  if (time >= track.back().time) return track.back().pose;
  const auto hi = std::upper_bound(track.begin(), track.end(), time,
                                   [](double t, const MrclamPose& p) { return t < p.time; });
  const auto lo = hi - 1;
  const double span = hi->time - lo->time;
  const double u = span > 0.0 ? (time - lo->time) / span : 0.0;
  const Pose2& a = lo->pose;
  const Pose2& b = hi->pose;
  return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), wrap_angle(a.theta + u * wrap_angle(b.theta - a.theta))};
}

bool covers(const std::vector<MrclamPose>& track, double time) {
  return !track.empty() && time >= track.front().time && time <= track.back().time;
}

std::vector<MrclamEvent> merged_events(const MrclamDataset& dataset) {
  std::vector<MrclamEvent> out;
  for (int r = 0; r < static_cast<int>(dataset.robots.size()); ++r) {
    const MrclamRobot& robot = dataset.robots[r];
    for (int i = 0; i < static_cast<int>(robot.odometry.size()); ++i)
      out.push_back({robot.odometry[i].time, r, MrclamEventKind::kOdometry, i});
    for (int i = 0; i < static_cast<int>(robot.measurements.size()); ++i)
      out.push_back({robot.measurements[i].time, r, MrclamEventKind::kMeasurement, i});
  }
  std::sort(out.begin(), out.end(), [](const MrclamEvent& a, const MrclamEvent& b) {
    if (a.time != b.time) return a.time < b.time;
    if (a.robot != b.robot) return a.robot < b.robot;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.index < b.index;
  });
  return out;
}

}  // namespace explora
