// The original tool's .map files (reference section 8), imported into scenarios; the crafted
// files are in tests/data/.
#include "explora/map_import.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "explora/config.h"
#include "explora/error.h"
#include "explora/scenario.h"

namespace fs = std::filesystem;
using namespace explora;

namespace {
std::string data(const char* name) { return (fs::path(EXPLORA_SOURCE_DIR) / "tests" / "data" / name).string(); }

// the message importing `text` (as x.map) is refused with; "" when it is accepted
std::string refusal(const std::string& text) {
  try {
    import_map_text(text, "x.map");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MapImport, WallsFeaturesStartsAndCountsAreHonoured) {
  const MapImport m = import_map_file(data("two_rooms.map"));
  const Scenario s = parse_scenario(m.yaml, "imported.yaml");
  EXPECT_EQ(s.name, "two_rooms");
  ASSERT_EQ(s.walls.size(), 6u);
  EXPECT_EQ(s.walls[2].a, Eigen::Vector2d(10, 8));  // the comment after WALL3's value is dropped
  EXPECT_EQ(s.walls[5].b, Eigen::Vector2d(5, 8));
  // NUMFEATURES = 4 though 5 FEAT lines: the first 4, and a warning about the fifth
  ASSERT_EQ(s.landmarks.size(), 4u);
  EXPECT_EQ(s.landmarks[2].position, Eigen::Vector3d(4.95, 1.5, 0.8));
  EXPECT_EQ(s.landmarks[3].id, 3);
  ASSERT_EQ(s.starts.size(), 2u);
  EXPECT_DOUBLE_EQ(s.starts[1].theta, 1.5707963);
  EXPECT_DOUBLE_EQ(s.bounds.xmax, 10.0);
  EXPECT_DOUBLE_EQ(s.bounds.ymax, 8.0);
  auto warned = [&](const std::string& what) {
    return std::any_of(m.warnings.begin(), m.warnings.end(), [&](const std::string& w) { return w.find(what) != std::string::npos; });
  };
  EXPECT_TRUE(warned("1 FEAT line(s) beyond NUMFEATURES = 4"));
  EXPECT_TRUE(warned("'BOGUS'"));
  EXPECT_TRUE(warned("'GRIDMAP'"));
  // the original tool reads descriptors as identities; the import says it does the same
  EXPECT_TRUE(warned("descriptor(s) are replaced by each landmark's index"));
}

TEST(MapImport, SettingsBecomeScenarioDefaults) {
  const Scenario s = load_scenario(data("two_rooms.map"));  // a .map loads directly
  TrialConfig c;
  apply_scenario_defaults(c, s);
  validate_config(c);
  EXPECT_DOUBLE_EQ(c.robot.v_max, 0.4);
  EXPECT_DOUBLE_EQ(c.robot.w_max, 0.8);
  EXPECT_DOUBLE_EQ(c.odometry.alpha3, 0.03);
  EXPECT_DOUBLE_EQ(c.camera.focal_px, 400);
  EXPECT_DOUBLE_EQ(c.camera.baseline, 0.12);
  EXPECT_DOUBLE_EQ(c.camera.range_max, 5.5);
  EXPECT_EQ(c.laser.beams, 181);
  EXPECT_DOUBLE_EQ(c.laser.angle_min_deg, -90);
  EXPECT_DOUBLE_EQ(c.laser.range_max, 7.5);
  ASSERT_EQ(c.robot.footprint.size(), 8u);
  EXPECT_DOUBLE_EQ(c.robot.footprint[2], -0.25);
}

TEST(MapImport, BadLinesNameFileLineAndKey) {
  try {
    import_map_file(data("bad_value.map"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 9);
    EXPECT_EQ(e.key(), "WALL1");
  }
  try {
    import_map_file(data("missing_wall.map"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "NUMWALLS");
    EXPECT_NE(std::string(e.what()).find("WALL2 is missing"), std::string::npos) << e.what();
  }
  // a gap in the numbering without a count line (fuzz regression: an uncaught out_of_range)
  EXPECT_EQ(refusal("WALL5 = 5 0 5 3\nWALL6 = 5 5 5 8\n"),
            "x.map:1:9: key 'WALL5' = '5 0 5 3': WALL1 is missing (without NUMWALLS, the WALL lines are numbered "
            "from 1)");
  // a count beyond an int (fuzz regression: an undefined conversion)
  EXPECT_EQ(refusal("DESCRIPTORLENGTH = 6666666666666666666666661\nWALL1 = 0 0 4 0\n"),
            "x.map:1:20: key 'DESCRIPTORLENGTH' = '6666666666666666666666661': must be at most 1000000");
  EXPECT_THROW(import_map_text("WALL1 0 0 1 1\n", "x.map"), InputError);  // no '='
  EXPECT_THROW(import_map_text("NUMROBOTS = 1\nR1 = 1 1 0\n", "x.map"), InputError);  // no walls
  EXPECT_THROW(import_map_text("WALL1 = 0 0 4 0\nWALL1 = 0 0 4 4\n", "x.map"), InputError);  // duplicate
}
