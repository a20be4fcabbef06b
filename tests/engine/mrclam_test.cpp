// Reading the UTIAS MRCLAM dataset: the single-file parsers on small inline files (CRLF, tabs,
// headers, robot sightings and unknown barcodes dropped, located errors), the .xz path through
// the real xz program, ground-truth interpolation, the merged event order, and the counts of the
// real dataset 6 where ../shared/data/mrclam_dataset6 exists.
#include "explora/mrclam.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "explora/error.h"
#include "support/shared_data.h"

namespace explora {
namespace {

namespace fs = std::filesystem;

const std::string kHeader =
    "# UTIAS Multi-Robot Cooperative Localization and Mapping Dataset\r\n"
    "# produced by Keith Leung (keith.leung@robotics.utias.utoronto.ca) 2009\r\n"
    "# Some Data Fomat:\r\n"
    "# Time [s]    ...\r\n";

const std::string kBarcodes = kHeader +
                              "  1 \t   5 \r\n  2 \t  14 \r\n  6 \t  63 \r\n  7 \t  81 \r\n";
const std::string kLandmarks = kHeader +
                               "  7 \t 0.68214396 \t -4.44595833 \t 0.00005198 \t 0.00026762 \r\n"
                               "  6 \t 0.58831396 \t -4.28264845 \t 0.00004570 \t 0.00027395 \r\n";
const std::string kMeasurements = kHeader +
                                  "1248444189.599 \t  63 \t  3.787 \t -0.257 \r\n"  // landmark 6
                                  "1248444189.599 \t  14 \t  6.758 \t -0.005 \r\n"  // robot 2: dropped
                                  "1248444189.828 \t  43 \t  6.600 \t -0.022 \r\n"  // unknown: dropped
                                  "1248444190.000 \t  81 \t  1.5 \t  0.5 \r\n";     // landmark 7
const std::string kOdometry = kHeader +
                              "1248444187.156 \t  0.086 \t -0.398 \r\n"
                              "1248444187.186 \t  0.086 \t -0.398 \r\n"
                              "1248444190.000 \t  0.0 \t 0.0 \r\n";
const std::string kGroundTruth =
    "# header without CR\n# second\n# third\n# fourth\n"
    "1248444187.000 \t 1.0 \t 2.0 \t 3.1 \n"
    "1248444188.000 \t 2.0 \t 4.0 \t -3.1 \n"
    "1248444190.000 \t 2.0 \t 4.0 \t -3.1 \n";

class MrclamFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("explora_mrclam_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }
  // compresses a file with the real xz program, which removes the original
  void xz(const std::string& name) const {
    const std::string cmd = "xz -z -q \"" + (dir_ / name).string() + "\"";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    ASSERT_TRUE(fs::exists(dir_ / (name + ".xz")));
    ASSERT_FALSE(fs::exists(dir_ / name));
  }
  fs::path dir_;
};

TEST(MrclamParse, BarcodesAndLandmarks) {
  const auto barcodes = parse_mrclam_barcodes(kBarcodes, "Barcodes.dat");
  ASSERT_EQ(barcodes.size(), 4u);
  EXPECT_EQ(barcodes.at(5), 1);
  EXPECT_EQ(barcodes.at(63), 6);
  EXPECT_EQ(barcodes.at(81), 7);
  const auto landmarks = parse_mrclam_landmarks(kLandmarks, "Landmark_Groundtruth.dat");
  ASSERT_EQ(landmarks.size(), 2u);
  // sorted by subject whatever the file order
  EXPECT_EQ(landmarks[0].subject, 6);
  EXPECT_DOUBLE_EQ(landmarks[0].position.x(), 0.58831396);
  EXPECT_DOUBLE_EQ(landmarks[0].position.y(), -4.28264845);
  EXPECT_DOUBLE_EQ(landmarks[1].stddev.y(), 0.00026762);
}

TEST(MrclamParse, MeasurementsDropRobotSightingsAndUnknownBarcodes) {
  const auto barcodes = parse_mrclam_barcodes(kBarcodes, "Barcodes.dat");
  MrclamRobot robot;
  parse_mrclam_measurements(kMeasurements, "Robot1_Measurement.dat", barcodes, robot);
  EXPECT_EQ(robot.measurement_lines, 4);
  EXPECT_EQ(robot.robot_sightings, 1);
  EXPECT_EQ(robot.unknown_barcodes, 1);
  ASSERT_EQ(robot.measurements.size(), 2u);
  EXPECT_EQ(robot.measurements[0].subject, 6);
  EXPECT_DOUBLE_EQ(robot.measurements[0].time, 1248444189.599);
  EXPECT_DOUBLE_EQ(robot.measurements[0].range, 3.787);
  EXPECT_DOUBLE_EQ(robot.measurements[0].bearing, -0.257);
  EXPECT_EQ(robot.measurements[1].subject, 7);
}

TEST(MrclamParse, OdometryAndGroundTruth) {
  const auto odo = parse_mrclam_odometry(kOdometry, "o");
  ASSERT_EQ(odo.size(), 3u);
  EXPECT_DOUBLE_EQ(odo[1].time, 1248444187.186);
  EXPECT_DOUBLE_EQ(odo[1].v, 0.086);
  EXPECT_DOUBLE_EQ(odo[1].w, -0.398);
  const auto gt = parse_mrclam_ground_truth(kGroundTruth, "g");
  ASSERT_EQ(gt.size(), 3u);
  EXPECT_DOUBLE_EQ(gt[1].pose.y, 4.0);
}

TEST(MrclamParse, BadLinesNameFileLineAndColumn) {
  try {
    parse_mrclam_odometry(kHeader + "1.0 \t 0.1 \t 0.2\r\n2.0 \t x0.1 \t 0.2\r\n", "Robot3_Odometry.dat");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "Robot3_Odometry.dat");
    EXPECT_EQ(e.where().line, 6);
    EXPECT_EQ(e.where().column, 7);
    EXPECT_EQ(e.value(), "x0.1");
  }
  try {
    parse_mrclam_odometry("1.0 0.1\n", "o");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 1);
    EXPECT_NE(e.rule().find("3 fields"), std::string::npos) << e.what();
  }
  // time going backwards
  EXPECT_THROW(parse_mrclam_ground_truth("2.0 0 0 0\n1.0 0 0 0\n", "g"), InputError);
  // a barcode listed twice
  EXPECT_THROW(parse_mrclam_barcodes("1 5\n2 5\n", "b"), InputError);
  EXPECT_THROW(parse_mrclam_barcodes("1 5.5\n", "b"), InputError);
}

TEST(MrclamInterpolate, LinearWithHeadingAcrossPi) {
  const auto gt = parse_mrclam_ground_truth(kGroundTruth, "g");
  const Pose2 mid = interpolate_pose(gt, 1248444187.5);
  EXPECT_NEAR(mid.x, 1.5, 1e-6);
  EXPECT_NEAR(mid.y, 3.0, 1e-6);
  // 3.1 -> -3.1 is a turn of 0.083 rad through pi, not of 6.2 rad through 0
  EXPECT_NEAR(std::abs(mid.theta), M_PI, 1e-6);
  const Pose2 quarter = interpolate_pose(gt, 1248444187.25);
  EXPECT_NEAR(quarter.theta, 3.1 + 0.25 * (2 * M_PI - 6.2), 1e-6);
  // held at the ends
  EXPECT_DOUBLE_EQ(interpolate_pose(gt, 0.0).x, 1.0);
  EXPECT_DOUBLE_EQ(interpolate_pose(gt, 2e9).x, 2.0);
  EXPECT_TRUE(covers(gt, 1248444189.0));
  EXPECT_FALSE(covers(gt, 1248444191.0));
}

TEST_F(MrclamFiles, LoadsPlainAndXzFilesAndMergesEvents) {
  write("Barcodes.dat", kBarcodes);
  write("Landmark_Groundtruth.dat", kLandmarks);
  write("Robot1_Odometry.dat", kOdometry);
  write("Robot1_Groundtruth.dat", kGroundTruth);
  write("Robot1_Measurement.dat", kMeasurements);
  xz("Robot1_Odometry.dat");
  xz("Robot1_Groundtruth.dat");
  EXPECT_EQ(read_mrclam_file((dir_ / "Robot1_Odometry.dat").string()), kOdometry);

  const MrclamDataset d = load_mrclam(dir_.string(), 1);
  ASSERT_EQ(d.robots.size(), 1u);
  EXPECT_EQ(d.landmarks.size(), 2u);
  EXPECT_EQ(d.robots[0].odometry.size(), 3u);
  EXPECT_EQ(d.robots[0].ground_truth.size(), 3u);
  EXPECT_EQ(d.robots[0].measurements.size(), 2u);
  EXPECT_EQ(d.content_hash.size(), 16u);

  // time order; at 1248444190.000 the odometry sample comes before the measurement
  const auto events = merged_events(d);
  ASSERT_EQ(events.size(), 5u);
  for (std::size_t i = 1; i < events.size(); ++i) EXPECT_LE(events[i - 1].time, events[i].time);
  EXPECT_EQ(events[3].kind, MrclamEventKind::kOdometry);
  EXPECT_EQ(events[3].index, 2);
  EXPECT_EQ(events[4].kind, MrclamEventKind::kMeasurement);
  EXPECT_EQ(events[4].index, 1);

  // the same content read again has the same hash; another content another
  EXPECT_EQ(load_mrclam(dir_.string(), 1).content_hash, d.content_hash);
  write("Robot1_Measurement.dat", kMeasurements + "1248444191.000 \t  81 \t  1.5 \t  0.5 \r\n");
  EXPECT_NE(load_mrclam(dir_.string(), 1).content_hash, d.content_hash);
}

TEST_F(MrclamFiles, MissingAndCorruptFilesAreInputErrors) {
  EXPECT_THROW(load_mrclam((dir_ / "nowhere").string()), InputError);
  write("Barcodes.dat", kBarcodes);
  write("Landmark_Groundtruth.dat", kLandmarks);
  try {
    load_mrclam(dir_.string(), 1);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.where().file.find("Robot1_Odometry.dat"), std::string::npos) << e.what();
  }
  write("Robot1_Odometry.dat.xz", "this is not xz data");
  EXPECT_THROW(read_mrclam_file((dir_ / "Robot1_Odometry.dat").string()), InputError);
}

// the real dataset: counts given by ../shared/data/SOURCES.md (B1)
TEST(MrclamDataset6, CountsMatchTheSources) {
  const fs::path dir = explora::testing::shared_data_dir() / "mrclam_dataset6";
  EXPLORA_REQUIRE_SHARED_DATA(fs::exists(dir / "Barcodes.dat"), "MRCLAM dataset 6 not found at " << dir.string());
  const MrclamDataset d = load_mrclam(dir.string());
  EXPECT_EQ(d.barcode_to_subject.size(), 20u);
  ASSERT_EQ(d.landmarks.size(), 15u);
  EXPECT_EQ(d.landmarks.front().subject, 6);
  EXPECT_EQ(d.landmarks.back().subject, 20);
  ASSERT_EQ(d.robots.size(), 5u);
  const int lines[] = {1942, 4031, 5627, 2399, 5378};
  const int sightings[] = {1534, 3239, 4348, 2023, 4239};
  for (int r = 0; r < 5; ++r) {
    const MrclamRobot& robot = d.robots[r];
    EXPECT_EQ(robot.measurement_lines, lines[r]) << "robot " << r + 1;
    EXPECT_EQ(static_cast<int>(robot.measurements.size()), sightings[r]) << "robot " << r + 1;
    EXPECT_EQ(robot.measurement_lines, sightings[r] + robot.robot_sightings + robot.unknown_barcodes);
    // about 70 Hz odometry and 100 Hz ground truth over about 900 s
    EXPECT_GT(robot.odometry.size(), 50000u);
    EXPECT_GT(robot.ground_truth.size(), 45000u);
    EXPECT_NEAR(robot.ground_truth.front().time, 1248444175.1, 0.1);
  }
  EXPECT_EQ(d.robots[0].unknown_barcodes + d.robots[2].unknown_barcodes + d.robots[3].unknown_barcodes, 6);
  EXPECT_NEAR(d.robots[0].ground_truth.back().time, 1248444947.0, 1.0);
  EXPECT_NEAR(d.robots[1].ground_truth.back().time, 1248445075.0, 1.0);
}

}  // namespace
}  // namespace explora
