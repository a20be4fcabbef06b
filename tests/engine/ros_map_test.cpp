// map_server maps: the yaml rules, PGM/PNG reading, thresholds and negate, map_saver writing.
#include "explora/ros_map.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "explora/error.h"
#include "support/shared_data.h"

namespace fs = std::filesystem;
using namespace explora;

namespace {

class RosMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("explora_ros_map_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

// a 3 x 2 P5 image: top row 0 (black), 254 (map_saver free), 205 (map_saver unknown); bottom row
// 255, 100, 128
std::string small_pgm() {
  std::string s = "P5\n# a comment\n3 2\n255\n";
  for (int v : {0, 254, 205, 255, 100, 128}) s.push_back(static_cast<char>(v));
  return s;
}

}  // namespace

TEST_F(RosMapTest, TrinaryThresholdsFollowMapServer) {
  write("m.pgm", small_pgm());
  const std::string yaml = write("m.yaml", "image: m.pgm\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\nnegate: 0\n"
                                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyMap m = load_ros_map(yaml);
  ASSERT_EQ(m.geometry.width, 3);
  ASSERT_EQ(m.geometry.height, 2);
  EXPECT_DOUBLE_EQ(m.geometry.origin_x, 1.0);
  EXPECT_DOUBLE_EQ(m.geometry.origin_y, -2.0);
  EXPECT_DOUBLE_EQ(m.geometry.resolution, 0.5);
  // image row 0 is the top: cell row 1
  EXPECT_EQ(m.at(0, 1), kMapOccupied);  // p = 1
  EXPECT_EQ(m.at(1, 1), kMapFree);      // p = 1/255 < 0.196
  EXPECT_EQ(m.at(2, 1), kMapUnknown);   // p = 50/255 = 0.19608, just above free_thresh
  EXPECT_EQ(m.at(0, 0), kMapFree);      // p = 0
  EXPECT_EQ(m.at(1, 0), kMapUnknown);   // p = 0.608, between the thresholds
  EXPECT_EQ(m.at(2, 0), kMapUnknown);   // p = 0.498
  EXPECT_TRUE(m.is_free(0, 0));
  EXPECT_FALSE(m.is_free(-1, 0));
  EXPECT_EQ(m.image_path, (dir_ / "m.pgm").lexically_normal().string());
}

TEST_F(RosMapTest, NegateAndScaleMode) {
  write("m.pgm", small_pgm());
  const OccupancyMap n = load_ros_map(write("n.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\n"));
  EXPECT_EQ(n.at(0, 1), kMapFree);      // black, negated: p = 0
  EXPECT_EQ(n.at(0, 0), kMapOccupied);  // white, negated: p = 1
  const OccupancyMap s = load_ros_map(write("s.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: scale\n"));
  // p = 0.608: 1 + 98 (0.608 - 0.196) / (0.65 - 0.196) = 89.9
  EXPECT_EQ(s.at(1, 0), 89);
  EXPECT_EQ(s.at(0, 1), kMapOccupied);
  EXPECT_FALSE(s.is_free(1, 0));
}

TEST_F(RosMapTest, AsciiPgmAndSixteenBit) {
  write("a.pgm", "P2\n2 1\n# max\n15\n0 15\n");
  const OccupancyMap a = load_ros_map(write("a.yaml", "image: a.pgm\nresolution: 1\norigin: [0, 0, 0]\n"));
  EXPECT_EQ(a.at(0, 0), kMapOccupied);
  EXPECT_EQ(a.at(1, 0), kMapFree);
  std::string wide = "P5\n2 1\n65535\n";
  for (int v : {0x00, 0x00, 0xff, 0xff}) wide.push_back(static_cast<char>(v));
  write("w.pgm", wide);
  const OccupancyMap w = load_ros_map(write("w.yaml", "image: w.pgm\nresolution: 1\norigin: [0, 0, 0]\n"));
  EXPECT_EQ(w.at(0, 0), kMapOccupied);
  EXPECT_EQ(w.at(1, 0), kMapFree);
}

TEST_F(RosMapTest, PngGreyRgbAndAlpha) {
  // RGBA pixels: white opaque, black opaque, white transparent, mid grey opaque
  const unsigned char rgba[] = {255, 255, 255, 255, 0, 0, 0, 255, 255, 255, 255, 0, 128, 128, 128, 255};
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = 4;
  png.height = 1;
  png.format = PNG_FORMAT_RGBA;
  ASSERT_TRUE(png_image_write_to_file(&png, (dir_ / "c.png").c_str(), 0, rgba, 0, nullptr));
  // trinary averages alpha in, as map_server does: the transparent white averages to 191 (p 0.25)
  const OccupancyMap t = load_ros_map(write("t.yaml", "image: c.png\nresolution: 1\norigin: [0, 0, 0]\n"));
  EXPECT_EQ(t.at(0, 0), kMapFree);
  EXPECT_EQ(t.at(1, 0), kMapOccupied);
  EXPECT_EQ(t.at(2, 0), kMapUnknown);
  EXPECT_EQ(t.at(3, 0), kMapUnknown);
  // scale mode: colours only, and a transparent pixel is unknown only when not free by colour
  const OccupancyMap s = load_ros_map(write("s.yaml", "image: c.png\nresolution: 1\norigin: [0, 0, 0]\nmode: scale\n"));
  EXPECT_EQ(s.at(2, 0), kMapFree);
  EXPECT_GT(s.at(3, 0), 0);
  EXPECT_LT(s.at(3, 0), kMapOccupied);
}

TEST_F(RosMapTest, SaveFollowsMapSaverAndReadsBack) {
  GridGeometry g;
  g.origin_x = -3.25;
  g.origin_y = 4.5;
  g.resolution = 0.05;
  g.width = 7;
  g.height = 5;
  std::vector<std::int8_t> cells(g.size());
  for (int i = 0; i < g.size(); ++i) cells[i] = i % 3 == 0 ? kMapFree : i % 3 == 1 ? kMapOccupied : kMapUnknown;
  const std::string yaml = (dir_ / "out.yaml").string();
  save_ros_map(yaml, g, cells);
  // the PGM header and pixel values of map_saver; row 0 of the file is the map's top row
  std::ifstream in(dir_ / "out.pgm", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(bytes.starts_with("P5\n# CREATOR: "));
  const std::size_t data = bytes.size() - static_cast<std::size_t>(g.size());
  EXPECT_TRUE(bytes.substr(0, data).ends_with("\n7 5\n255\n"));
  const int top_left = g.index(0, g.height - 1);
  const unsigned char expected = cells[top_left] == kMapFree ? 254 : cells[top_left] == kMapOccupied ? 0 : 205;
  EXPECT_EQ(static_cast<unsigned char>(bytes[data]), expected);
  const OccupancyMap back = load_ros_map(yaml);
  EXPECT_EQ(back.geometry, g);
  EXPECT_EQ(back.cells, cells);
}

TEST_F(RosMapTest, BadInputNamesFileLineKeyAndRule) {
  write("m.pgm", small_pgm());
  auto error_of = [&](const std::string& text) {
    try {
      load_ros_map(write("bad.yaml", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("image: m.pgm\nresolution: 0\norigin: [0, 0, 0]\n").find("bad.yaml:2:13: key 'resolution'"),
            std::string::npos);
  EXPECT_NE(error_of("image: m.pgm\nresolution: 1\norigin: [0, 0]\n").find("key 'origin'"), std::string::npos);
  EXPECT_NE(error_of("image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: raw\n").find("'raw' is not supported"),
            std::string::npos);
  EXPECT_NE(error_of("image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\ncolour: 3\n").find("unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n").find("free_thresh"),
            std::string::npos);
  EXPECT_NE(error_of("image: none.pgm\nresolution: 1\norigin: [0, 0, 0]\n").find("none.pgm"), std::string::npos);
  write("t.pgm", "P5\n4 4\n255\nab");
  EXPECT_NE(error_of("image: t.pgm\nresolution: 1\norigin: [0, 0, 0]\n").find("truncated"), std::string::npos);
  write("x.pgm", "hello");
  EXPECT_NE(error_of("image: x.pgm\nresolution: 1\norigin: [0, 0, 0]\n").find("unsupported image"), std::string::npos);
}

// the shares of occupied / free / unknown cells that ../shared/data/SOURCES.md states
TEST(RosMapReal, CellSharesMatchTheSources) {
  const fs::path data = explora::testing::shared_data_dir();
  struct Case {
    const char* yaml;
    double occupied, free, unknown;  // %
  };
  const Case cases[] = {{"willow_garage/willow_garage.yaml", 1.2, 49.9, 48.9},
                        {"mit_stata_basement/stata_basement.yaml", 0.8, 13.8, 85.4}};
  int found = 0;
  for (const Case& c : cases) {
    if (!fs::exists(data / c.yaml)) continue;
    ++found;
    const OccupancyMap m = load_ros_map((data / c.yaml).string());
    double n[3] = {0, 0, 0};
    for (std::int8_t v : m.cells) ++n[v == kMapOccupied ? 0 : v == kMapFree ? 1 : 2];
    const double total = static_cast<double>(m.cells.size()) / 100.0;
    // SOURCES.md rounds to 0.1 %
    EXPECT_NEAR(n[0] / total, c.occupied, 0.051) << c.yaml;
    EXPECT_NEAR(n[1] / total, c.free, 0.051) << c.yaml;
    EXPECT_NEAR(n[2] / total, c.unknown, 0.051) << c.yaml;
  }
  const fs::path b31 = data / "mit_building_31" / "building_31.yaml";
  if (fs::exists(b31)) {
    ++found;
    const OccupancyMap m = load_ros_map(b31.string());
    EXPECT_EQ(m.geometry.width, 693);
    EXPECT_EQ(m.geometry.height, 648);
    EXPECT_DOUBLE_EQ(m.geometry.origin_x, -26.0);
    // "binary with no unknown cells": up to a few anti-aliased pixels (under 0.1 %) it is
    long unknown = 0;
    for (std::int8_t v : m.cells) unknown += v == kMapUnknown;
    EXPECT_LT(static_cast<double>(unknown) / m.cells.size(), 0.001);
  }
  EXPLORA_REQUIRE_SHARED_DATA(found > 0, "no real maps found under " << data.string());
}
