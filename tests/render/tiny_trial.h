// A tiny recorded trial for the renderer's tests and benchmark: a 6 m x 4 m room with one inner
// wall, one robot driving along x for 10 steps, two grid snapshots, a plan and landmark estimates.
#pragma once

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "explora/config.h"
#include "explora/store.h"
#include "explora/world.h"

namespace explora::render::test_support {

inline constexpr const char* kTinyTrialId = "00000000000071a7";

/// Removes a database and its SQLite sidecar files.
inline void remove_db(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(path + suffix);
}

inline const char* tiny_scenario_yaml() {
  return "name: tiny\n"
         "bounds: [0, 0, 6, 4]\n"
         "walls:\n"
         "  - [0, 0, 6, 0]\n"
         "  - [6, 0, 6, 4]\n"
         "  - [6, 4, 0, 4]\n"
         "  - [0, 4, 0, 0]\n"
         "  - [4, 0, 4, 2.5]\n"
         "landmarks:\n"
         "  points:\n"
         "    - [1, 0, 1]\n"
         "    - [2, 4, 1]\n"
         "    - [4, 1, 1]\n"
         "    - [5, 4, 1]\n"
         "    - [0, 2, 1]\n"
         "robots:\n"
         "  starts:\n"
         "    - [1, 1.5, 0]\n";
}

/// The robot's true pose at a step of the tiny trial.
inline Pose2 tiny_true_pose(int step) { return {1.0 + 0.25 * step, 1.5 + 0.05 * step, 0.08 * step}; }

/// Writes the tiny trial into a new database at `path` (replacing any file there).
inline void write_tiny_trial(const std::string& path, int steps = 10) {
  remove_db(path);
  auto store = Store::open(path, OpenMode::kReadWrite);
  const Scenario scenario = parse_scenario(tiny_scenario_yaml(), "<tiny>");
  TrialConfig config;
  config.robots = 1;
  config.slam.backend = "ekf";
  TrialInfo info;
  info.trial_id = kTinyTrialId;
  info.scenario_name = scenario.name;
  info.scenario_hash = scenario.content_hash;
  info.scenario_content = scenario.content;
  info.planner = "nearest-frontier";
  info.slam = "ekf";
  info.robots = 1;
  info.seed = 1;
  info.config_json = config_to_json(config).dump();
  info.code_version = "test";
  info.start_poses = {tiny_true_pose(0)};
  auto recorder = store->make_recorder();
  recorder->begin(info);

  const World world(scenario, config.grid.resolution, config.grid.margin);
  const GridGeometry& g = world.geometry();
  // the grid knows what lies within 2 m + 0.25 m per step of the start, walls occupied
  auto states_at = [&](int step) {
    std::vector<std::uint8_t> s(g.size(), static_cast<std::uint8_t>(CellState::kUnknown));
    const double reach = 2.0 + 0.25 * step;
    for (int c = 0; c < g.size(); ++c) {
      const Eigen::Vector2d p = g.cell_center(c);
      if (!scenario.bounds.contains(p.x(), p.y()) || p.x() > reach) continue;
      s[c] = static_cast<std::uint8_t>(world.occupied()[c] ? CellState::kOccupied : CellState::kFree);
    }
    return s;
  };
  for (int step = 0; step < steps; ++step) {
    StepRecord r;
    r.team.step = step;
    r.team.time = 0.5 * (step + 1);
    r.team.explored_fraction = 0.3 + 0.05 * step;
    RobotStepRecord robot;
    robot.true_pose = tiny_true_pose(step);
    robot.estimated_pose = {robot.true_pose.x + 0.02 * step, robot.true_pose.y - 0.015 * step, robot.true_pose.theta + 0.01};
    robot.pose_covariance = Eigen::Vector3d(0.002 + 0.001 * step, 0.001 + 0.0005 * step, 0.001).asDiagonal();
    robot.pose_covariance(0, 1) = robot.pose_covariance(1, 0) = 0.0004 * step;
    robot.has_goal = true;
    robot.goal = {5.0, 3.2};
    robot.behaviour = "frontier";
    r.robots.push_back(robot);
    if (step == 0)
      r.events.push_back(make_event(0, 0, "PLAN",
                                    {{"goal", {5.0, 3.2}}, {"score", 1.0}, {"terms", nlohmann::json::object()},
                                     {"path_cells", 40}, {"clusters", 2},
                                     {"path", {{1.0, 1.5}, {3.0, 2.0}, {4.5, 2.9}, {5.0, 3.2}}}}));
    recorder->record_step(r);
    if (step == 0 || step == steps - 1) recorder->record_grid(step, g, states_at(step));
  }
  std::vector<LandmarkEstimate> estimates;
  for (const Landmark& m : scenario.landmarks) {
    LandmarkEstimate e;
    e.id = m.id;
    e.true_id = m.id;
    e.position = m.position + Eigen::Vector3d(0.08, -0.05, 0.0);
    e.covariance = Eigen::Vector3d(0.004, 0.0015, 0.002).asDiagonal();
    estimates.push_back(e);
  }
  recorder->record_landmarks(estimates);
  TrialResult result;
  result.status = "finished";
  result.termination = "done";
  result.reason = "test";
  result.metrics.steps = steps;
  result.metrics.map_error_rms_m = 0.094;
  recorder->finish(result);
}

/// A per-process temporary path.
inline std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("explora_render_" + std::to_string(::getpid()) + "_" + name)).string();
}

/// The 0xRRGGBB colour of one pixel of an ARGB32/RGB24 image.
inline unsigned pixel(cairo_surface_t* s, int x, int y) {
  cairo_surface_flush(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  return reinterpret_cast<const std::uint32_t*>(data + y * cairo_image_surface_get_stride(s))[x] & 0xffffffu;
}

/// Largest channel difference between two 0xRRGGBB colours.
inline int colour_distance(unsigned a, unsigned b) {
  int d = 0;
  for (int shift : {0, 8, 16}) d = std::max(d, std::abs(static_cast<int>((a >> shift) & 0xff) - static_cast<int>((b >> shift) & 0xff)));
  return d;
}

/// Compares an image with tests/render/data/NAME: the mean channel difference must stay under
/// 1.5 (of 255) and under 1 % of the pixels may differ by more than 64 (anti-aliasing and font
/// rasterisation move a few edge pixels between Cairo and FreeType versions).
/// EXPLORA_UPDATE_REFERENCES=1 rewrites the reference instead.
inline void expect_matches_reference(cairo_surface_t* image, const std::string& name) {
  const std::string ref = std::string(EXPLORA_SOURCE_DIR) + "/tests/render/data/" + name;
  const char* update = std::getenv("EXPLORA_UPDATE_REFERENCES");
  if (update && std::string(update) == "1") {
    ASSERT_EQ(cairo_surface_write_to_png(image, ref.c_str()), CAIRO_STATUS_SUCCESS) << ref;
    GTEST_SKIP() << "rewrote " << ref;
  }
  cairo_surface_t* expected = cairo_image_surface_create_from_png(ref.c_str());
  ASSERT_EQ(cairo_surface_status(expected), CAIRO_STATUS_SUCCESS)
      << ref << " is missing: run with EXPLORA_UPDATE_REFERENCES=1 to make it";
  const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
  ASSERT_EQ(cairo_image_surface_get_width(expected), w) << ref;
  ASSERT_EQ(cairo_image_surface_get_height(expected), h) << ref;
  double sum = 0.0;
  int far = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned a = pixel(image, x, y), b = pixel(expected, x, y);
      for (int shift : {0, 8, 16}) sum += std::abs(static_cast<int>((a >> shift) & 0xff) - static_cast<int>((b >> shift) & 0xff));
      far += colour_distance(a, b) > 64;
    }
  cairo_surface_destroy(expected);
  const double mean = sum / (3.0 * w * h);
  EXPECT_LT(mean, 1.5) << name << ": mean channel difference " << mean;
  EXPECT_LT(far, w * h / 100) << name << ": " << far << " pixels differ by more than 64";
  if (::testing::Test::HasFailure()) {
    const std::string actual = temp_path("actual_" + name);
    cairo_surface_write_to_png(image, actual.c_str());
    ADD_FAILURE() << "the rendered image is at " << actual;
  }
}

}  // namespace explora::render::test_support
