// Scenario files: the bundled worlds, landmark generation, and every validation rule with the
// exact location it reports.
#include "explora/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <unistd.h>
#include <vector>

#include "explora/error.h"
#include "explora/rng.h"

namespace explora {
namespace {

double distance_to_walls(const Scenario& s, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& segment : s.all_segments()) best = std::min(best, point_segment_distance(p, segment));
  return best;
}

bool inside_polygon(const Scenario& s, const Eigen::Vector2d& p) {
  for (const auto& polygon : s.polygons) {
    if (point_in_polygon(p, polygon)) return true;
  }
  return false;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// a minimal valid scenario, for tests that only need one thing to differ
constexpr const char* kMinimal = R"(name: t
bounds: [0, 0, 10, 10]
walls:
  - [0, 0, 10, 0]
robots:
  starts:
    - [5, 5, 0]
)";

TEST(Scenario, BundledScenariosAreListedAndParse) {
  const std::vector<std::string> names = bundled_scenario_names();
  for (const char* expected : {"blocks", "rooms", "small"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const std::string& name : names) {
    const Scenario s = load_scenario(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.landmarks.empty()) << name;
    EXPECT_EQ(s.starts.size(), 5u) << name;
    EXPECT_EQ(s.source_path, (std::filesystem::path(bundled_scenario_dir()) / (name + ".yaml")).string());
  }
}

TEST(Scenario, BlocksMatchesTheReferenceLayout) {
  const Scenario s = load_scenario("blocks");
  EXPECT_EQ(s.bounds.xmin, 0.0);
  EXPECT_EQ(s.bounds.xmax, 38.0);
  EXPECT_EQ(s.bounds.ymax, 26.0);
  EXPECT_EQ(s.polygons.size(), 6u);
  EXPECT_GE(s.landmarks.size(), 280u);
  EXPECT_LE(s.landmarks.size(), 320u);
  ASSERT_EQ(s.starts.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.starts[i], (Pose2{i + 1.0, 1.0, 0.0}));
  // corridors between blocks are 2 m: the corridor centre lines are 1 m from every wall
  EXPECT_NEAR(distance_to_walls(s, {13.0, 7.0}), 1.0, 1e-12);
  EXPECT_NEAR(distance_to_walls(s, {7.0, 13.0}), 1.0, 1e-12);
}

TEST(Scenario, RoomsHasAboutFourHundredFiftyLandmarks) {
  const Scenario s = load_scenario("rooms");
  EXPECT_GE(s.landmarks.size(), 400u);
  EXPECT_LE(s.landmarks.size(), 500u);
  ASSERT_EQ(s.starts.size(), 5u);
  for (const Pose2& p : s.starts) EXPECT_EQ(p.y, 1.0);
}

TEST(Scenario, ExtentTakesInEveryWallPolygonAndLandmark) {
  Scenario s;
  s.bounds = {0, 0, 10, 10};
  EXPECT_EQ(s.extent().xmin, 0);
  EXPECT_EQ(s.extent().ymax, 10);
  s.walls.push_back({{-2, 1}, {3, 1}});
  s.polygons.push_back({{4, 4}, {12, 4}, {12, 5}});
  s.landmarks.push_back({7, {5, -3, 1.5}});
  s.landmarks.push_back({8, {5, 11.5, 0.5}});
  const Bounds e = s.extent();
  EXPECT_EQ(e.xmin, -2);
  EXPECT_EQ(e.xmax, 12);
  EXPECT_EQ(e.ymin, -3);
  EXPECT_EQ(e.ymax, 11.5);
}

TEST(Scenario, SmallStartsAreSpreadAndClearOfWalls) {
  const Scenario s = load_scenario("small");
  EXPECT_EQ(s.bounds.width(), 12.0);
  EXPECT_EQ(s.bounds.height(), 10.0);
  ASSERT_EQ(s.starts.size(), 5u);
  for (std::size_t i = 0; i < s.starts.size(); ++i) {
    EXPECT_GE(distance_to_walls(s, s.starts[i].position()), 0.8) << i;
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE((s.starts[i].position() - s.starts[j].position()).norm(), 0.8) << i << " " << j;
    }
  }
}

// every free place a 0.5 m square robot fits (clearance >= its 0.354 m circumradius, with margin)
// is reachable from the first start: no room is sealed off by a too-narrow door
TEST(Scenario, EveryOpenPlaceOfTheBundledScenariosIsReachable) {
  constexpr double kResolution = 0.1;
  constexpr double kClearance = 0.4;
  for (const std::string& name : bundled_scenario_names()) {
    const Scenario s = load_scenario(name);
    const int nx = static_cast<int>(std::round(s.bounds.width() / kResolution));
    const int ny = static_cast<int>(std::round(s.bounds.height() / kResolution));
    auto centre = [&](int ix, int iy) {
      return Eigen::Vector2d(s.bounds.xmin + (ix + 0.5) * kResolution, s.bounds.ymin + (iy + 0.5) * kResolution);
    };
    std::vector<char> open(static_cast<std::size_t>(nx) * ny, 0);
    for (int iy = 0; iy < ny; ++iy) {
      for (int ix = 0; ix < nx; ++ix) {
        const Eigen::Vector2d p = centre(ix, iy);
        open[iy * nx + ix] = !inside_polygon(s, p) && distance_to_walls(s, p) >= kClearance;
      }
    }
    std::vector<char> seen(open.size(), 0);
    const Eigen::Vector2d start = s.starts.front().position();
    const int sx = static_cast<int>((start.x() - s.bounds.xmin) / kResolution);
    const int sy = static_cast<int>((start.y() - s.bounds.ymin) / kResolution);
    ASSERT_TRUE(open[sy * nx + sx]) << name;
    std::vector<int> stack{sy * nx + sx};
    seen[stack.back()] = 1;
    while (!stack.empty()) {
      const int cell = stack.back();
      stack.pop_back();
      const int ix = cell % nx, iy = cell / nx;
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int jx = ix + dx, jy = iy + dy;
        if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
        const int next = jy * nx + jx;
        if (open[next] && !seen[next]) {
          seen[next] = 1;
          stack.push_back(next);
        }
      }
    }
    int unreachable = 0;
    for (std::size_t i = 0; i < open.size(); ++i) unreachable += open[i] && !seen[i];
    EXPECT_EQ(unreachable, 0) << name;
    // every start sits in that same open space
    for (const Pose2& p : s.starts) {
      const int ix = static_cast<int>((p.x - s.bounds.xmin) / kResolution);
      const int iy = static_cast<int>((p.y - s.bounds.ymin) / kResolution);
      EXPECT_TRUE(seen[iy * nx + ix]) << name;
    }
  }
}

TEST(Scenario, GeneratedLandmarksLieOnWallsOutsideSolids) {
  for (const std::string& name : bundled_scenario_names()) {
    const Scenario s = load_scenario(name);
    for (std::size_t i = 0; i < s.landmarks.size(); ++i) {
      const Landmark& l = s.landmarks[i];
      EXPECT_EQ(l.id, static_cast<int>(i));
      const Eigen::Vector2d p = l.position.head<2>();
      EXPECT_LE(distance_to_walls(s, p), 0.06) << name << " landmark " << i;
      EXPECT_FALSE(inside_polygon(s, p)) << name << " landmark " << i;
      EXPECT_TRUE(s.bounds.contains(p.x(), p.y()));
      EXPECT_EQ(l.position.z(), 1.0);
    }
  }
}

TEST(Scenario, ParsingIsDeterministic) {
  const std::string text = read_text(bundled_scenario_dir() + "/rooms.yaml");
  const Scenario a = parse_scenario(text, "a.yaml");
  const Scenario b = parse_scenario(text, "b.yaml");
  EXPECT_EQ(a.content_hash, b.content_hash);
  ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
  for (std::size_t i = 0; i < a.landmarks.size(); ++i) {
    EXPECT_EQ(a.landmarks[i].id, b.landmarks[i].id);
    EXPECT_EQ(a.landmarks[i].position, b.landmarks[i].position);
  }
  EXPECT_EQ(a.content, text);
  // 16 lower-case hex digits, and the FNV-1a of the content
  EXPECT_EQ(a.content_hash.size(), 16u);
  EXPECT_EQ(a.content_hash.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(std::stoull(a.content_hash, nullptr, 16), fnv1a64(text.data(), text.size()));
  // one changed byte (a comment) changes the hash
  EXPECT_NE(parse_scenario(text + "#\n", "c.yaml").content_hash, a.content_hash);
}

TEST(Scenario, AllSegmentsClosesEachPolygon) {
  const Scenario s = parse_scenario(R"(name: t
bounds: [0, 0, 10, 10]
walls: [[0, 0, 10, 0]]
polygons: [[[2, 2], [4, 2], [3, 4]]]
robots: {starts: [[7, 7, 0]]}
)", "<text>");
  const std::vector<Segment> segments = s.all_segments();
  ASSERT_EQ(segments.size(), 4u);
  EXPECT_EQ(segments[0].b, Eigen::Vector2d(10, 0));
  EXPECT_EQ(segments[1].a, Eigen::Vector2d(2, 2));
  EXPECT_EQ(segments[3].a, Eigen::Vector2d(3, 4));
  EXPECT_EQ(segments[3].b, Eigen::Vector2d(2, 2));
  EXPECT_TRUE(s.landmarks.empty());  // no landmarks key: zero landmarks is fine
  EXPECT_TRUE(s.defaults_yaml.empty());
  EXPECT_FALSE(s.placement.has_value());
}

TEST(Scenario, GenerateSpacesLandmarksFromHalfASpacing) {
  const Scenario s = parse_scenario(R"(name: t
bounds: [0, 0, 10, 10]
walls: [[0, 5, 10, 5]]
landmarks: {generate: {spacing: 2, height: 0.7}}
robots: {starts: [[5, 2, 0]]}
)", "<text>");
  ASSERT_EQ(s.landmarks.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    // free walls: on the wall line itself
    EXPECT_NEAR(s.landmarks[i].position.x(), 1.0 + 2.0 * i, 1e-12);
    EXPECT_EQ(s.landmarks[i].position.y(), 5.0);
    EXPECT_EQ(s.landmarks[i].position.z(), 0.7);
  }
}

TEST(Scenario, GenerateOffsetsPolygonLandmarksOutwardWhateverTheWinding) {
  for (const char* polygon : {"[[4, 4], [6, 4], [6, 6], [4, 6]]", "[[4, 4], [4, 6], [6, 6], [6, 4]]"}) {
    const Scenario s = parse_scenario(std::string(R"(name: t
bounds: [0, 0, 10, 10]
polygons: [)") + polygon + R"(]
landmarks: {generate: {spacing: 1, offset: 0.05}}
robots: {starts: [[1, 1, 0]]}
)", "<text>");
    ASSERT_EQ(s.landmarks.size(), 8u) << polygon;
    for (const Landmark& l : s.landmarks) {
      // 0.05 m outside the 2 m square centred on (5, 5): on the square of half-side 1.05
      const double chebyshev = std::max(std::abs(l.position.x() - 5.0), std::abs(l.position.y() - 5.0));
      EXPECT_NEAR(chebyshev, 1.05, 1e-12) << polygon;
    }
  }
}

std::string jittered(int seed) {
  return "name: t\nbounds: [0, 0, 10, 10]\nwalls: [[0, 5, 10, 5]]\n"
         "landmarks: {generate: {spacing: 1, jitter: 0.3, seed: " + std::to_string(seed) + "}}\n"
         "robots: {starts: [[5, 2, 0]]}\n";
}

TEST(Scenario, JitterStaysWithinItsRangeAndFollowsTheSeed) {
  const Scenario a = parse_scenario(jittered(1), "<text>");
  const Scenario b = parse_scenario(jittered(1), "<text>");
  const Scenario c = parse_scenario(jittered(2), "<text>");
  ASSERT_EQ(a.landmarks.size(), 10u);
  ASSERT_EQ(c.landmarks.size(), 10u);
  int moved = 0, differ = 0;
  for (std::size_t i = 0; i < a.landmarks.size(); ++i) {
    const double nominal = 0.5 + static_cast<double>(i);
    EXPECT_LE(std::abs(a.landmarks[i].position.x() - nominal), 0.3);
    EXPECT_EQ(a.landmarks[i].position, b.landmarks[i].position);
    moved += std::abs(a.landmarks[i].position.x() - nominal) > 1e-9;
    differ += a.landmarks[i].position != c.landmarks[i].position;
  }
  EXPECT_GE(moved, 9);   // a uniform draw hits exactly 0 with probability ~0
  EXPECT_GE(differ, 9);  // another seed, another draw
}

TEST(Scenario, ListedLandmarksKeepTheirOrderAsIds) {
  const Scenario s = parse_scenario(R"(name: t
bounds: [0, 0, 10, 10]
walls: [[0, 0, 10, 0]]
landmarks:
  points:
    - [1, 2, 1]
    - [3, 4, 0.5]
robots: {starts: [[5, 5, 0]]}
)", "<text>");
  ASSERT_EQ(s.landmarks.size(), 2u);
  EXPECT_EQ(s.landmarks[1].id, 1);
  EXPECT_EQ(s.landmarks[1].position, Eigen::Vector3d(3, 4, 0.5));
}

TEST(Scenario, GroupedPlacementTakesDefaultsAndOverrides) {
  const Scenario s = parse_scenario(R"(name: t
bounds: [0, 0, 10, 10]
walls: [[0, 0, 10, 0]]
robots: {placement: grouped-random, max_distance: 4.5, min_visible_cells: 12}
)", "<text>");
  ASSERT_TRUE(s.placement.has_value());
  EXPECT_TRUE(s.starts.empty());
  EXPECT_EQ(s.placement->max_distance, 4.5);
  EXPECT_EQ(s.placement->min_visible_cells, 12);
  EXPECT_EQ(s.placement->min_separation, 0.85);
  EXPECT_EQ(s.placement->min_landmarks_seen, 4);
  EXPECT_EQ(s.placement->clearance, 0.4);
}

TEST(Scenario, DefaultsAreKeptAsYamlText) {
  const Scenario s = parse_scenario(std::string(kMinimal) + "defaults:\n  laser: {beams: 180}\n  robots: 3\n",
                                    "<text>");
  // the text is re-read by the configuration code; here only check it holds both keys, nested
  EXPECT_NE(s.defaults_yaml.find("laser:"), std::string::npos) << s.defaults_yaml;
  EXPECT_NE(s.defaults_yaml.find("beams: 180"), std::string::npos) << s.defaults_yaml;
  EXPECT_NE(s.defaults_yaml.find("robots: 3"), std::string::npos) << s.defaults_yaml;
  EXPECT_EQ(s.defaults_yaml.find("name:"), std::string::npos) << s.defaults_yaml;
}

TEST(Scenario, LoadResolvesBareNamesThroughTheEnvironment) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("explora_scenario_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "custom.yaml") << kMinimal; }
  { std::ofstream(dir / "notes.txt") << "not a scenario"; }
  // whatever the caller's environment holds is put back at the end
  const char* previous = std::getenv("EXPLORA_SCENARIO_DIR");
  const std::string saved = previous != nullptr ? previous : "";
  const bool had_previous = previous != nullptr;
  unsetenv("EXPLORA_SCENARIO_DIR");
  const std::string bundled = bundled_scenario_dir();
  ASSERT_EQ(setenv("EXPLORA_SCENARIO_DIR", dir.c_str(), 1), 0);
  EXPECT_EQ(bundled_scenario_dir(), dir.string());
  EXPECT_EQ(bundled_scenario_names(), std::vector<std::string>{"custom"});
  EXPECT_EQ(load_scenario("custom").name, "t");
  unsetenv("EXPLORA_SCENARIO_DIR");
  EXPECT_EQ(bundled_scenario_dir(), bundled);
  // a path with a slash or an extension is taken as it is
  EXPECT_EQ(load_scenario((dir / "custom.yaml").string()).source_path, (dir / "custom.yaml").string());
  std::filesystem::remove_all(dir);
  if (had_previous) setenv("EXPLORA_SCENARIO_DIR", saved.c_str(), 1);
}

TEST(Scenario, MissingFileNamesThePath) {
  try {
    load_scenario("/nonexistent/dir/world.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "/nonexistent/dir/world.yaml");
    EXPECT_EQ(e.where().line, 0);
    EXPECT_STREQ(e.what(), "/nonexistent/dir/world.yaml: cannot read file");
  }
  try {
    load_scenario("no_such_bundled_world");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no_such_bundled_world.yaml: cannot read file"), std::string::npos) << what;
    EXPECT_NE(what.find("small"), std::string::npos) << what;  // lists what there is
  }
  // a directory is not a readable file either
  EXPECT_THROW(load_scenario(bundled_scenario_dir() + "/"), InputError);
}

TEST(Scenario, SyntaxErrorsAreLocated) {
  try {
    parse_scenario("name: t\nbounds: [0, 0, 10, 10\nwalls: []\n", "bad.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "bad.yaml");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_GE(e.where().column, 1);
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("bad.yaml:3:", 0), 0u) << what;
    EXPECT_NE(what.find("YAML syntax: "), std::string::npos) << what;
  }
}

struct ScenarioBadCase {
  const char* what;      // label
  std::string yaml;
  int line;
  int column;
  const char* key;
  const char* value;
  const char* rule;
};

std::string with_robots(const std::string& head, const std::string& starts) {
  return head + "robots:\n  starts:\n" + starts;
}

const char* const kHead = "name: t\nbounds: [0, 0, 10, 10]\nwalls:\n  - [0, 0, 10, 0]\n";

TEST(Scenario, EveryRuleIsReportedWithItsLocation) {
  const std::vector<ScenarioBadCase> cases = {
      {"unknown top-level key", std::string("colour: red\n") + kMinimal, 1, 1, "colour", "red", "unknown key"},
      {"unknown nested key", std::string(kHead) + "robots:\n  speed: 2\n  starts: [[5, 5, 0]]\n", 6, 3,
       "robots.speed", "2", "unknown key"},
      {"unknown generate key", std::string(kMinimal) + "landmarks:\n  generate: {spacing: 1, color: 2}\n", 9, 26,
       "landmarks.generate.color", "2", "unknown key"},
      {"duplicate key", std::string(kMinimal) + "name: u\n", 8, 1, "name", "u", "duplicate key"},
      {"string for a number", "name: t\nbounds: [0, 0, ten, 10]\n", 2, 16, "bounds[2]", "ten", "must be a number"},
      {"short list", "name: t\nbounds: [0, 0, 10]\n", 2, 9, "bounds", "[0, 0, 10]", "must be a list of 4 numbers"},
      {"bounds too large", "name: t\nbounds: [0, 0, 1e300, 10]\n", 2, 9, "bounds", "[0, 0, 1e300, 10]",
       "bounds must lie within +-1e6 m"},
      {"bounds inverted", "name: t\nbounds: [10, 0, 0, 10]\n", 2, 9, "bounds", "[10, 0, 0, 10]",
       "xmax must exceed xmin"},
      {"name not a string", "name: [a, b]\n", 1, 7, "name", "[a, b]", "must be a string"},
      {"name missing", "bounds: [0, 0, 1, 1]\n", 1, 1, "name", "", "is required"},
      {"root not a mapping", "- 1\n- 2\n", 1, 1, "", "[1, 2]", "a scenario must be a YAML mapping"},
      {"zero-length wall", "name: t\nbounds: [0, 0, 10, 10]\nwalls:\n  - [0, 0, 10, 0]\n  - [1, 1, 1, 1]\n", 5, 5,
       "walls[1]", "[1, 1, 1, 1]", "a wall must have non-zero length"},
      {"wall out of bounds", "name: t\nbounds: [0, 0, 10, 10]\nwalls: [[0, 0, 11, 0]]\n", 3, 9, "walls[0]",
       "[0, 0, 11, 0]", "wall endpoints must lie within bounds"},
      {"wall of 3 numbers", "name: t\nbounds: [0, 0, 10, 10]\nwalls: [[0, 0, 1]]\n", 3, 9, "walls[0]", "[0, 0, 1]",
       "must be a list of 4 numbers"},
      {"polygon of 2 points", "name: t\nbounds: [0, 0, 10, 10]\npolygons:\n  - [[1, 1], [2, 2]]\n", 4, 5,
       "polygons[0]", "[[1, 1], [2, 2]]", "at least 3"},
      {"flat polygon", "name: t\nbounds: [0, 0, 10, 10]\npolygons:\n  - [[1, 1], [2, 2], [3, 3]]\n", 4, 5,
       "polygons[0]", "[[1, 1], [2, 2], [3, 3]]", "non-zero area"},
      {"empty world", "name: t\nbounds: [0, 0, 10, 10]\nwalls: []\nrobots: {starts: [[1, 1, 0]]}\n", 1, 1, "", "",
       "a scenario needs at least one wall or polygon"},
      {"zero spacing", std::string(kMinimal) + "landmarks: {generate: {spacing: 0}}\n", 8, 33,
       "landmarks.generate.spacing", "0", "must be > 0"},
      {"negative jitter", std::string(kMinimal) + "landmarks: {generate: {jitter: -0.1}}\n", 8, 32,
       "landmarks.generate.jitter", "-0.1", "must be >= 0"},
      {"negative seed", std::string(kMinimal) + "landmarks: {generate: {seed: -1}}\n", 8, 30,
       "landmarks.generate.seed", "-1", "non-negative integer"},
      {"too many landmarks", std::string(kMinimal) + "landmarks: {generate: {spacing: 1e-9}}\n", 8, 33,
       "landmarks.generate.spacing", "1e-9", "more than 100000 landmarks"},
      {"points and generate", std::string(kMinimal) + "landmarks: {points: [], generate: {}}\n", 8, 12,
       "landmarks", "{points: [], generate: {}}", "exactly one of 'points' or 'generate'"},
      {"landmark of 2 numbers", std::string(kMinimal) + "landmarks:\n  points:\n    - [1, 2]\n", 10, 7,
       "landmarks.points[0]", "[1, 2]", "must be a list of 3 numbers"},
      {"theta not finite", with_robots(kHead, "    - [5, 5, .nan]\n"), 7, 14, "robots.starts[0][2]", ".nan",
       "must be a finite number"},
      {"starts overlap", with_robots(kHead, "    - [5, 5, 0]\n    - [5.3, 5, 1]\n"), 8, 7, "robots.starts[1]",
       "[5.3, 5, 1]", "start poses must be at least 0.5 m apart"},
      {"start on a wall", with_robots(kHead, "    - [5, 0.2, 0]\n"), 7, 7, "robots.starts[0]", "[5, 0.2, 0]",
       "start poses must be at least 0.3 m from every wall"},
      {"start in a polygon",
       "name: t\nbounds: [0, 0, 10, 10]\npolygons: [[[2, 2], [8, 2], [8, 8], [2, 8]]]\nrobots:\n  starts:\n"
       "    - [5, 5, 0]\n",
       6, 7, "robots.starts[0]", "[5, 5, 0]", "start poses must not lie inside a solid polygon"},
      {"start out of bounds", with_robots(kHead, "    - [11, 5, 0]\n"), 7, 7, "robots.starts[0]", "[11, 5, 0]",
       "start poses must lie within bounds"},
      {"no starts", with_robots(kHead, "    []\n"), 7, 5, "robots.starts", "[]", "needs at least one pose"},
      {"starts and placement", std::string(kHead) + "robots: {starts: [[5, 5, 0]], placement: grouped-random}\n", 5,
       9, "robots", "{starts: [[5, 5, 0]], placement: grouped-random}", "exactly one of 'starts' or 'placement'"},
      {"unknown placement", std::string(kHead) + "robots: {placement: spread}\n", 5, 21, "robots.placement",
       "spread", "must be 'grouped-random'"},
      {"placement distance", std::string(kHead) + "robots: {placement: grouped-random, max_distance: 0}\n", 5, 51,
       "robots.max_distance", "0", "must be > 0"},
      {"placement cells", std::string(kHead) + "robots: {placement: grouped-random, min_visible_cells: 2.5}\n", 5,
       56, "robots.min_visible_cells", "2.5", "must be an integer"},
      {"robots missing", kHead, 1, 1, "robots", "", "is required"},
      {"defaults not a mapping", std::string(kMinimal) + "defaults: [1]\n", 8, 11, "defaults", "[1]",
       "must be a mapping"},
      {"ros map file missing", std::string(kMinimal) + "map: building.yaml\n", 8, 6, "map", "building.yaml",
       "cannot read the map file"},
  };
  for (const ScenarioBadCase& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      parse_scenario(c.yaml, "case.yaml");
      ADD_FAILURE() << "no error for: " << c.yaml;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.where().file, "case.yaml");
      EXPECT_EQ(e.where().line, c.line) << what;
      EXPECT_EQ(e.where().column, c.column) << what;
      EXPECT_EQ(e.key(), c.key) << what;
      EXPECT_EQ(e.value(), c.value) << what;
      EXPECT_NE(e.rule().find(c.rule), std::string::npos) << what;
      // the message carries all of it, in the documented format
      if (*c.key != '\0') {
        EXPECT_NE(what.find(std::string("key '") + c.key + "' = '" + c.value + "': "), std::string::npos) << what;
      }
      EXPECT_NE(what.find(c.rule), std::string::npos) << what;
      EXPECT_EQ(what.rfind("case.yaml:" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": ", 0), 0u)
          << what;
    }
  }
}

// mutated copies of a real file: each must parse or fail as InputError, nothing else
TEST(Scenario, MutatedFilesParseOrFailCleanly) {
  const std::string original = read_text(bundled_scenario_dir() + "/small.yaml");
  ASSERT_FALSE(original.empty());
  const std::string alphabet = "[]{}:,-#'\"\n 0123456789.ae&*!|>%@`?\t";
  Rng rng(20240601);
  int parsed = 0, rejected = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::string text = original;
    const int edits = 1 + static_cast<int>(rng.uniform_index(3));
    for (int k = 0; k < edits && !text.empty(); ++k) {
      const std::size_t at = rng.uniform_index(text.size());
      switch (rng.uniform_index(3)) {
        case 0: text.erase(at, 1); break;
        case 1: text.insert(at, 1, text[at]); break;
        default: text[at] = alphabet[rng.uniform_index(alphabet.size())]; break;
      }
    }
    try {
      parse_scenario(text, "mutant.yaml");
      ++parsed;
    } catch (const InputError& e) {
      ++rejected;
      EXPECT_EQ(std::string(e.what()).rfind("mutant.yaml", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << " threw " << e.what() << " for:\n" << text;
    }
  }
  // both outcomes occur, so the mutations neither all miss nor all break the file
  EXPECT_GT(parsed, 0);
  EXPECT_GT(rejected, 0);
}

TEST(InputError, MessageFormat) {
  EXPECT_STREQ(InputError({"a.yaml", 3, 7}, "robots", "2", "must be > 2").what(), "a.yaml:3:7: key 'robots' = '2': must be > 2");
  EXPECT_STREQ(InputError({"a.yaml", 0, 0}, "robots", "2", "must be > 2").what(), "a.yaml: key 'robots' = '2': must be > 2");
  EXPECT_STREQ(InputError({"a.yaml", 0, 0}, "cannot read file").what(), "a.yaml: cannot read file");
  const InputError e({"--set", 0, 0}, "x", "y", "z");
  EXPECT_EQ(e.where().file, "--set");
  EXPECT_EQ(e.key(), "x");
  EXPECT_EQ(e.value(), "y");
  EXPECT_EQ(e.rule(), "z");
}

TEST(TrialFailure, MessageFormat) {
  const TrialFailure f(42, "pose is NaN");
  EXPECT_STREQ(f.what(), "step 42: pose is NaN");
  EXPECT_EQ(f.step(), 42);
  EXPECT_EQ(f.reason(), "pose is NaN");
}

}  // namespace
}  // namespace explora
