#include "explora/render/map_view.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "explora/error.h"
#include "tiny_trial.h"

namespace explora::render {
namespace {

using namespace test_support;

class MapViewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    db_ = new std::string(temp_path("map.db"));
    write_tiny_trial(*db_);
  }
  static void TearDownTestSuite() {
    remove_db(*db_);
    delete db_;
  }
  void SetUp() override {
    store_ = Store::open(*db_, OpenMode::kReadOnly);
    trial_ = TrialFrames::load(*store_, kTinyTrialId);
  }
  static std::string* db_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<TrialFrames> trial_;
};
std::string* MapViewTest::db_ = nullptr;

TEST_F(MapViewTest, FramesFollowTheStore) {
  EXPECT_EQ(trial_->first_step(), 0);
  EXPECT_EQ(trial_->last_step(), 9);
  const Frame f = trial_->frame(4);
  ASSERT_EQ(f.robots.size(), 1u);
  EXPECT_EQ(f.robots[0].record.true_pose, tiny_true_pose(4));
  EXPECT_EQ(f.robots[0].trajectory_length, 5);
  ASSERT_NE(f.grid, nullptr);
  EXPECT_EQ(f.grid->step, 0);  // the latest snapshot at or before step 4
  ASSERT_NE(f.robots[0].plan, nullptr);
  EXPECT_EQ(f.robots[0].plan->path.size(), 4u);
  EXPECT_FALSE(f.final);
  EXPECT_TRUE(trial_->frame(100).final);
  EXPECT_EQ(trial_->frame(100).grid->step, 9);
  EXPECT_FALSE(f.frontier_cells->empty());
  EXPECT_NEAR(trial_->map_error_rms(), 0.094, 1e-12);
}

TEST_F(MapViewTest, RobotIsDrawnWhereTheStoreSaysItIs) {
  MapOptions options;
  options.legend = false;
  options.trajectories = false;
  MapView view(*trial_, default_style(), options);
  for (const int step : {2, 7}) {
    const Frame f = trial_->frame(step);
    cairo_surface_t* image = view.render_image(f, 640, 480);
    // a point inside the footprint, behind the centre: clear of the heading line and the outline
    const Pose2& pose = f.robots[0].record.true_pose;
    const Eigen::Vector2d inside = view.to_device(pose.transform({-0.12, 0.1}), 640, 480);
    EXPECT_LE(colour_distance(pixel(image, static_cast<int>(inside.x()), static_cast<int>(inside.y())), 0x1f77b4), 2)
        << "step " << step;
    // and not where the robot was five steps away
    const Eigen::Vector2d away = view.to_device(tiny_true_pose(step < 5 ? step + 5 : step - 5).transform({-0.12, 0.1}), 640, 480);
    EXPECT_GT(colour_distance(pixel(image, static_cast<int>(away.x()), static_cast<int>(away.y())), 0x1f77b4), 30);
  }
}

TEST_F(MapViewTest, MatchesTheReferenceImages) {
  MapView view(*trial_, default_style());
  expect_matches_reference(view.render_image(trial_->frame(9), 480, 320), "tiny_default_final.png");
  MapOptions laser;
  laser.laser_rays = true;
  MapView lecture(*trial_, lecture_style(), laser);
  expect_matches_reference(lecture.render_image(trial_->frame(4), 480, 320), "tiny_lecture_step4.png");
}

TEST_F(MapViewTest, SvgAndPdfAreValid) {
  MapView view(*trial_, default_style());
  for (const ImageFormat format : {ImageFormat::kSvg, ImageFormat::kPdf, ImageFormat::kPng}) {
    const std::string path = temp_path(std::string("map.") + extension(format));
    view.write(trial_->frame(9), format, path, 640, 400);
    std::ifstream in(path, std::ios::binary);
    const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_GT(content.size(), 1000u) << path;
    if (format == ImageFormat::kPdf) {
      EXPECT_EQ(content.substr(0, 4), "%PDF");
      EXPECT_NE(content.find("%%EOF"), std::string::npos);
    }
    if (format == ImageFormat::kSvg) {
      EXPECT_NE(content.find("<svg"), std::string::npos);
      EXPECT_NE(content.find("</svg>"), std::string::npos);
    }
    if (format == ImageFormat::kPng) {
      EXPECT_EQ(content.substr(1, 3), "PNG");
    }
    std::filesystem::remove(path);
  }
}

TEST_F(MapViewTest, UnwritablePathNamesTheFile) {
  MapView view(*trial_, default_style());
  try {
    view.write(trial_->frame(0), ImageFormat::kPdf, "/nonexistent-dir/x.pdf", 100, 100);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.pdf"), std::string::npos) << e.what();
  }
}

TEST_F(MapViewTest, BadNamesAreInputErrors) {
  EXPECT_THROW(style_by_name("neon"), InputError);
  EXPECT_THROW(image_format_by_name("gif"), InputError);
  EXPECT_THROW(TrialFrames::load(*store_, "ffffffffffffffff"), InputError);
  EXPECT_EQ(lecture_style().name, "lecture");
}

}  // namespace
}  // namespace explora::render
