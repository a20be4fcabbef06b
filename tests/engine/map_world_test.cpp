// Map worlds: boundary walls, landmarks along occupied boundaries, cropping, and the `map:` key
// of scenario files (relative paths, bounds from the map, the stored text re-parsing elsewhere).
#include "map_world.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "explora/error.h"
#include "explora/scenario.h"
#include "explora/world.h"

namespace fs = std::filesystem;
using namespace explora;

namespace {

// a w x h map, occupied on its border, free inside, with an unknown block
OccupancyMap room_map(int w, int h, double resolution = 0.1) {
  OccupancyMap m;
  m.geometry.origin_x = 2.0;
  m.geometry.origin_y = -1.0;
  m.geometry.resolution = resolution;
  m.geometry.width = w;
  m.geometry.height = h;
  m.cells.assign(m.geometry.size(), kMapFree);
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix)
      if (ix == 0 || iy == 0 || ix == w - 1 || iy == h - 1) m.cells[m.geometry.index(ix, iy)] = kMapOccupied;
  return m;
}

double total_length(const std::vector<Segment>& walls) {
  double sum = 0.0;
  for (const Segment& s : walls) sum += (s.b - s.a).norm();
  return sum;
}

class MapScenarioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("explora_map_world_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "maps");
    // 60 x 40 cells of 0.1 m: a 6 m x 4 m room; a 1 m x 1 m pillar in the middle
    OccupancyMap m = room_map(60, 40);
    for (int iy = 15; iy < 25; ++iy)
      for (int ix = 25; ix < 35; ++ix) m.cells[m.geometry.index(ix, iy)] = kMapOccupied;
    map_ = m;
    save_ros_map((dir_ / "maps" / "room.yaml").string(), m.geometry, m.cells);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
  OccupancyMap map_;
};

constexpr const char* kScenario = R"(name: room
map: maps/room.yaml
landmarks:
  generate: {spacing: 1.0, height: 0.8}
robots:
  starts:
    - [3.0, 0.0, 0]
    - [6.5, 2.0, 1.57]
)";

}  // namespace

TEST(MapWorld, BoundaryWallsTraceTheFreeRegion) {
  const OccupancyMap m = room_map(20, 10);
  const std::vector<Segment> walls = map_boundary_walls(m);
  // the free interior is 18 x 8 cells: one rectangle of perimeter 2 (18 + 8) cells, in 4 runs
  EXPECT_EQ(walls.size(), 4u);
  EXPECT_NEAR(total_length(walls), 2 * (18 + 8) * 0.1, 1e-9);
  for (const Segment& s : walls) EXPECT_TRUE(s.a.x() == s.b.x() || s.a.y() == s.b.y());
  // a free cell on the map's edge is sealed by the edge itself
  OccupancyMap open = m;
  open.cells[open.geometry.index(0, 5)] = kMapFree;
  EXPECT_NEAR(total_length(map_boundary_walls(open)), 2 * (18 + 8) * 0.1 + 2 * 0.1, 1e-9);
}

TEST(MapWorld, CropKeepsTheOverlappingCells) {
  const OccupancyMap m = room_map(20, 10);
  const OccupancyMap c = crop_map(m, {2.25, -0.95, 2.95, 0.0});
  EXPECT_EQ(c.geometry.width, 8);   // cells 2..9 overlap x 2.25..2.95
  EXPECT_EQ(c.geometry.height, 10);  // rows 0..9 span y -1.0..0.0
  EXPECT_NEAR(c.geometry.origin_x, 2.2, 1e-12);
  EXPECT_NEAR(c.geometry.origin_y, -1.0, 1e-12);
  EXPECT_EQ(c.at(0, 0), kMapOccupied);
  const OccupancyMap none = crop_map(m, {100, 100, 101, 101});
  EXPECT_EQ(none.geometry.size(), 0);
}

TEST(MapWorld, LandmarksAreSpacedAndTouchOccupiedCells) {
  const OccupancyMap m = room_map(80, 50);
  constexpr double kSpacing = 0.7;
  const std::vector<Landmark> lms = map_boundary_landmarks(m, kSpacing, 1.5, 0.0, 7, 10);
  ASSERT_FALSE(lms.empty());
  const GridGeometry& g = m.geometry;
  for (std::size_t i = 0; i < lms.size(); ++i) {
    EXPECT_EQ(lms[i].id, static_cast<int>(10 + i));
    EXPECT_EQ(lms[i].position.z(), 1.5);
    const int ix = g.world_to_cell_x(lms[i].position.x()), iy = g.world_to_cell_y(lms[i].position.y());
    EXPECT_TRUE(m.is_free(ix, iy));
    EXPECT_TRUE(m.at(ix - 1, iy) > 0 || m.at(ix + 1, iy) > 0 || m.at(ix, iy - 1) > 0 || m.at(ix, iy + 1) > 0);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((lms[i].position - lms[j].position).norm(), kSpacing - 1e-9);
  }
  // along the inner perimeter (2 (78 + 48) cells) greedy thinning keeps between one landmark per
  // 2 spacings and one per spacing
  const double perimeter = 2 * (78 + 48) * 0.1;
  EXPECT_GE(lms.size(), perimeter / (2 * kSpacing));
  EXPECT_LE(lms.size(), perimeter / kSpacing + 4);
  // jitter moves them by at most its bound, never out of free space, and is seeded
  const std::vector<Landmark> jittered = map_boundary_landmarks(m, kSpacing, 1.5, 0.3, 7, 10);
  ASSERT_EQ(jittered.size(), lms.size());
  int moved = 0;
  for (std::size_t i = 0; i < lms.size(); ++i) {
    const Eigen::Vector3d d = jittered[i].position - lms[i].position;
    EXPECT_LE(std::abs(d.x()), 0.3);
    EXPECT_LE(std::abs(d.y()), 0.3);
    moved += d.norm() > 0.0;
    EXPECT_TRUE(m.is_free(g.world_to_cell_x(jittered[i].position.x()), g.world_to_cell_y(jittered[i].position.y())));
  }
  EXPECT_GT(moved, 0);
  EXPECT_EQ(map_boundary_landmarks(m, kSpacing, 1.5, 0.3, 7, 10)[3].position, jittered[3].position);
}

TEST_F(MapScenarioTest, BoundsComeFromTheMapAndTheWorldFollowsIt) {
  const Scenario s = load_scenario(write("room.yaml", kScenario));
  ASSERT_TRUE(s.map);
  EXPECT_DOUBLE_EQ(s.bounds.xmin, 2.0);
  EXPECT_DOUBLE_EQ(s.bounds.ymin, -1.0);
  EXPECT_NEAR(s.bounds.xmax, 8.0, 1e-9);
  EXPECT_NEAR(s.bounds.ymax, 3.0, 1e-9);
  EXPECT_EQ(s.starts.size(), 2u);
  EXPECT_FALSE(s.landmarks.empty());
  for (const Landmark& l : s.landmarks) EXPECT_EQ(l.position.z(), 0.8);

  // the world at the map's own resolution: the reachable space is exactly the map's free cells
  const World world(s, 0.1, 1.0);
  const std::vector<std::uint8_t> reach = world.reachable_free(s.starts);
  long reachable = 0;
  for (auto v : reach) reachable += v;
  long free_cells = 0;
  for (auto v : map_.cells) free_cells += v == kMapFree;
  EXPECT_EQ(reachable, free_cells);
  // rays from the start stop on the room's inner faces: x = 2.1 and the pillar at x = 4.5
  EXPECT_NEAR(world.cast_ray({3.0, 0.0}, M_PI, 10.0), 0.9, 1e-9);
  EXPECT_NEAR(world.cast_ray({3.0, 0.3}, 0.0, 10.0), 4.9, 1e-9) << "below the pillar the ray goes to the far wall";
  EXPECT_NEAR(world.cast_ray({3.0, 1.0}, 0.0, 10.0), 1.5, 1e-9);
}

TEST_F(MapScenarioTest, BoundsCropTheMap) {
  std::string text = kScenario;
  text.replace(text.find("map:"), 0, "bounds: [2.0, -1.0, 4.0, 3.0]\n");
  text.replace(text.find("    - [6.5, 2.0, 1.57]\n"), 24, "");
  const Scenario s = load_scenario(write("crop.yaml", text));
  EXPECT_NEAR(s.bounds.xmax, 4.0, 1e-9);
  EXPECT_EQ(s.map->geometry.width, 20);
  // the crop edge is sealed: a ray to +x stops there
  const World world(s, 0.1, 1.0);
  EXPECT_NEAR(world.cast_ray({3.0, 0.0}, 0.0, 10.0), 1.0, 1e-9);
}

TEST_F(MapScenarioTest, StoredTextReparsesAnywhereWithTheSameHash) {
  const Scenario s = load_scenario(write("room.yaml", kScenario));
  const fs::path old = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  const Scenario again = parse_scenario(s.content, "<stored>");
  fs::current_path(old);
  EXPECT_EQ(again.content_hash, s.content_hash);
  EXPECT_EQ(again.walls.size(), s.walls.size());
  EXPECT_EQ(again.landmarks.size(), s.landmarks.size());
  // the same text next to another image is another world, hence another hash
  OccupancyMap other = map_;
  other.cells[other.geometry.index(12, 33)] = kMapOccupied;
  save_ros_map((dir_ / "maps" / "room.yaml").string(), other.geometry, other.cells);
  EXPECT_NE(load_scenario((dir_ / "room.yaml").string()).content_hash, s.content_hash);
}

TEST_F(MapScenarioTest, ErrorsPointAtTheScenario) {
  auto error_of = [&](const std::string& text) {
    try {
      load_scenario(write("bad.yaml", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string missing = kScenario;
  missing.replace(missing.find("maps/room.yaml"), 14, "maps/none.yaml");
  EXPECT_NE(error_of(missing).find("bad.yaml:2:6: key 'map'"), std::string::npos) << error_of(missing);
  EXPECT_NE(error_of(missing).find("none.yaml"), std::string::npos);
  std::string in_pillar = kScenario;
  in_pillar.replace(in_pillar.find("[3.0, 0.0, 0]"), 13, "[5.0, 1.0, 0]");
  EXPECT_NE(error_of(in_pillar).find("robots.starts[0]"), std::string::npos) << error_of(in_pillar);
  std::string outside = kScenario;
  outside.replace(outside.find("map:"), 0, "bounds: [50, 50, 60, 60]\n");
  EXPECT_NE(error_of(outside).find("must overlap the map"), std::string::npos) << error_of(outside);
}
