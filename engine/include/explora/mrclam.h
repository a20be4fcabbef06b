// The UTIAS Multi-Robot Cooperative Localization and Mapping dataset (Leung, Halpern, Barfoot,
// Liu, IJRR 30(8), 2011): barcodes, landmark ground truth, and per robot odometry (time v w),
// range-bearing measurements and Vicon ground truth. Files are read as they are, or from their
// `.xz` form through the `xz` program (xz-utils), decompressed into memory.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "explora/geometry.h"

namespace explora {

/// Subjects 1-5 are robots, 6-20 landmarks.
inline constexpr int kMrclamRobots = 5;
inline constexpr int kMrclamFirstLandmarkSubject = 6;

struct MrclamLandmark {
  int subject = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, Vicon
  Eigen::Vector2d stddev = Eigen::Vector2d::Zero();    // m, of the Vicon survey
};

/// A velocity sample: holds from its time until the next sample.
struct MrclamOdometry {
  double time = 0.0;  // s, Unix
  double v = 0.0;     // m/s, forward
  double w = 0.0;     // rad/s, counter-clockwise
};

/// A landmark sighting (robot sightings and unknown barcodes are dropped on reading).
struct MrclamMeasurement {
  double time = 0.0;    // s, Unix
  int subject = 0;      // the landmark's subject number (6-20)
  double range = 0.0;   // m
  double bearing = 0.0; // rad, from the robot's heading
};

struct MrclamPose {
  double time = 0.0;  // s, Unix
  Pose2 pose;
};

struct MrclamRobot {
  std::vector<MrclamOdometry> odometry;         // time-ordered
  std::vector<MrclamMeasurement> measurements;  // time-ordered, landmark sightings only
  std::vector<MrclamPose> ground_truth;         // time-ordered
  int measurement_lines = 0;     // every measurement line of the file
  int robot_sightings = 0;       // lines naming a robot (subjects 1-5), dropped
  int unknown_barcodes = 0;      // lines whose barcode is not in Barcodes.dat, dropped
};

struct MrclamDataset {
  std::string dir;
  std::string content_hash;  // 16 hex digits, FNV-1a over the text of every file read, in order
  std::map<int, int> barcode_to_subject;
  std::vector<MrclamLandmark> landmarks;  // in subject order
  std::vector<MrclamRobot> robots;        // robot r is subject r + 1
};

/// Parsers of the single files, for text already read (`path` names it in errors). Lines starting
/// with '#' and blank lines are skipped; CR line ends and any mix of tabs and spaces are accepted.
/// Bad lines throw InputError naming file, line and column.
std::map<int, int> parse_mrclam_barcodes(const std::string& text, const std::string& path);
std::vector<MrclamLandmark> parse_mrclam_landmarks(const std::string& text, const std::string& path);
std::vector<MrclamOdometry> parse_mrclam_odometry(const std::string& text, const std::string& path);
std::vector<MrclamPose> parse_mrclam_ground_truth(const std::string& text, const std::string& path);
/// Measurements with barcodes mapped to subjects; robot sightings and unknown barcodes are
/// counted in `robot` and dropped.
void parse_mrclam_measurements(const std::string& text, const std::string& path,
                               const std::map<int, int>& barcode_to_subject, MrclamRobot& robot);

/// The text of `path`, or of `path`.xz decompressed by `xz -dc` when only that exists. Throws
/// InputError when neither can be read or xz fails.
std::string read_mrclam_file(const std::string& path);

/// Reads a dataset directory (Barcodes.dat, Landmark_Groundtruth.dat, RobotN_{Odometry,
/// Measurement,Groundtruth}.dat[.xz] for N = 1..robots).
MrclamDataset load_mrclam(const std::string& dir, int robots = kMrclamRobots);

/// The ground-truth pose at `time`, linear between samples (heading along the shorter arc) and
/// held at the ends. `track` must not be empty.
Pose2 interpolate_pose(const std::vector<MrclamPose>& track, double time);
/// True when `time` lies within the track's first and last sample.
bool covers(const std::vector<MrclamPose>& track, double time);

enum class MrclamEventKind { kOdometry = 0, kMeasurement = 1 };

/// One record of the merged stream: robot r's odometry or measurement number `index`.
struct MrclamEvent {
  double time = 0.0;
  int robot = 0;
  MrclamEventKind kind = MrclamEventKind::kOdometry;
  int index = 0;
};

/// Every odometry sample and measurement of every robot, ordered by time, then robot, then
/// odometry before measurements, then file order (a total, deterministic order).
std::vector<MrclamEvent> merged_events(const MrclamDataset& dataset);

}  // namespace explora
