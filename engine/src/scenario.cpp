// Scenario files: YAML text -> a validated Scenario. Every rule a file can break is checked here,
// so the simulator can trust what it gets; every problem becomes an InputError that points at the
// line and column of the offending node (docs/scenarios.md lists the rules).
#include "explora/scenario.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <type_traits>

#include "explora/error.h"
#include "explora/map_import.h"
#include "explora/rng.h"
#include "map_world.h"

#ifndef EXPLORA_SCENARIO_DIR
#define EXPLORA_SCENARIO_DIR "scenarios"
#endif

namespace explora {

namespace {

constexpr double kMinStartSeparation = 0.5;   // m, between two fixed start poses
constexpr double kMinStartClearance = 0.3;    // m, from a fixed start pose to any wall
constexpr double kMinWallLength = 1e-9;       // m, shorter walls are rejected as zero-length
constexpr double kMinPolygonArea = 1e-9;      // m^2
constexpr double kMaxLandmarks = 100000;      // a guard against a tiny spacing eating all memory
constexpr double kMaxCoordinate = 1e6;       // m, bound on |bounds|
constexpr std::size_t kMaxValueText = 80;     // characters of a value quoted in a message

// the YAML text of a node on one line, shortened for messages
std::string value_text(const YAML::Node& node) {
  std::string text;
  try {
    if (!node.IsDefined() || node.IsNull()) return "";
    if (node.IsScalar()) {
      text = node.Scalar();
    } else {
      YAML::Emitter out;
      out.SetSeqFormat(YAML::Flow);
      out.SetMapFormat(YAML::Flow);
      out << node;
      text = out.c_str();
    }
  } catch (const YAML::Exception&) {
    return "?";
  }
  std::replace(text.begin(), text.end(), '\n', ' ');
  if (text.size() > kMaxValueText) text = text.substr(0, kMaxValueText - 3) + "...";
  return text;
}

std::string join(std::initializer_list<const char*> names) {
  std::string text;
  for (const char* name : names) text += (text.empty() ? "" : ", ") + std::string(name);
  return text;
}

// walks the YAML tree; keeps the file name and turns rule breaks into located InputErrors
class ScenarioParser {
 public:
  explicit ScenarioParser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& rule) const {
    throw InputError(where(at.Mark()), key, value_text(at), rule);
  }
  [[noreturn]] void fail_at(const YAML::Mark& mark, const std::string& key, const std::string& value,
                            const std::string& rule) const {
    throw InputError(where(mark), key, value, rule);
  }

  SourceLocation where(const YAML::Mark& mark) const {
    if (mark.line < 0) return {file_, 0, 0};
    return {file_, mark.line + 1, mark.column + 1};
  }

  // checks that node is a mapping whose keys are unique scalars from `allowed`
  void check_mapping(const YAML::Node& node, const std::string& path,
                     std::initializer_list<const char*> allowed) const {
    if (!node.IsMap()) fail(node, path, "must be a mapping");
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      // copies: the iterator hands out a temporary pair
      const YAML::Node key = it->first;
      const YAML::Node value = it->second;
      if (!key.IsScalar()) fail(key, path, "keys must be plain names");
      const std::string name = key.Scalar();
      const std::string full = path.empty() ? name : path + "." + name;
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; }) ==
          allowed.end()) {
        fail_at(key.Mark(), full, value_text(value), "unknown key (allowed: " + join(allowed) + ")");
      }
      if (!seen.insert(name).second) fail_at(key.Mark(), full, value_text(value), "duplicate key");
    }
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "must be a number");
    double value = 0.0;
    if (!YAML::convert<double>::decode(node, value)) fail(node, path, "must be a number");
    if (!std::isfinite(value)) fail(node, path, "must be a finite number");
    return value;
  }

  int integer(const YAML::Node& node, const std::string& path) const {
    int value = 0;
    if (!node.IsScalar() || !YAML::convert<int>::decode(node, value)) fail(node, path, "must be an integer");
    return value;
  }

  std::uint64_t unsigned_integer(const YAML::Node& node, const std::string& path) const {
    std::uint64_t value = 0;
    // the leading-sign check keeps "-1" from wrapping round on any yaml-cpp version
    if (!node.IsScalar() || node.Scalar().starts_with("-") || !YAML::convert<std::uint64_t>::decode(node, value)) {
      fail(node, path, "must be a non-negative integer");
    }
    return value;
  }

  std::string text(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(node, path, "must be a string");
    return node.Scalar();
  }

  // a list of exactly `count` numbers, e.g. one wall [x1, y1, x2, y2]
  std::vector<double> numbers(const YAML::Node& node, const std::string& path, std::size_t count,
                              const char* shape) const {
    if (!node.IsSequence() || node.size() != count) {
      fail(node, path, fmt::format("must be a list of {} numbers {}", count, shape));
    }
    std::vector<double> values;
    for (std::size_t i = 0; i < count; ++i) values.push_back(number(node[i], fmt::format("{}[{}]", path, i)));
    return values;
  }

  const YAML::Node& list(const YAML::Node& node, const std::string& path) const {
    if (!node.IsSequence()) fail(node, path, "must be a list");
    return node;
  }

 private:
  std::string file_;
};

// twice the signed area (shoelace); positive for counter-clockwise polygons
double twice_signed_area(const std::vector<Eigen::Vector2d>& polygon) {
  double sum = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
    sum += p.x() * q.y() - q.x() * p.y();
  }
  return sum;
}

bool inside_any_polygon(const Scenario& s, const Eigen::Vector2d& p) {
  for (const auto& polygon : s.polygons) {
    if (point_in_polygon(p, polygon)) return true;
  }
  return false;
}

struct GenerateOptions {
  double spacing = 1.27;  // m along each segment
  double height = 1.0;    // m, z of every landmark
  double jitter = 0.0;    // m, uniform +- along the segment
  std::uint64_t seed = 1;
  double offset = 0.05;   // m off polygon edges, outward
};

// landmarks every `spacing` metres along each wall and polygon edge, starting spacing/2 from
// the segment's start; polygon-edge landmarks move outward so none sits inside a solid
std::vector<Landmark> generate_landmarks(const Scenario& s, const GenerateOptions& options) {
  Rng rng = Rng::stream(options.seed, StreamKind::kLandmarks, 0);
  std::vector<Landmark> landmarks;
  auto place_along = [&](const Segment& segment, const Eigen::Vector2d& outward) {
    const Eigen::Vector2d d = segment.b - segment.a;
    const double length = d.norm();
    const Eigen::Vector2d u = d / length;
    for (double t = options.spacing / 2.0; t < length; t += options.spacing) {
      // one draw per landmark whatever the jitter, so the stream layout does not depend on it
      const double along = std::clamp(t + rng.uniform(-options.jitter, options.jitter), 0.0, length);
      const Eigen::Vector2d p = segment.a + along * u + options.offset * outward;
      if (!s.bounds.contains(p.x(), p.y()) || inside_any_polygon(s, p)) continue;
      landmarks.push_back({static_cast<int>(landmarks.size()), Eigen::Vector3d(p.x(), p.y(), options.height)});
    }
  };
  for (const Segment& wall : s.walls) place_along(wall, Eigen::Vector2d::Zero());
  for (const auto& polygon : s.polygons) {
    const double orientation = twice_signed_area(polygon) > 0.0 ? 1.0 : -1.0;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Segment edge{polygon[i], polygon[(i + 1) % polygon.size()]};
      const Eigen::Vector2d u = (edge.b - edge.a).normalized();
      // right-hand normal points out of a counter-clockwise polygon
      place_along(edge, orientation * Eigen::Vector2d(u.y(), -u.x()));
    }
  }
  return landmarks;
}

void parse_landmarks(const ScenarioParser& parser, const YAML::Node& node, Scenario& s, const OccupancyMap* map) {
  parser.check_mapping(node, "landmarks", {"points", "generate"});
  const YAML::Node points = node["points"];
  const YAML::Node generate = node["generate"];
  if (points.IsDefined() == generate.IsDefined()) {
    parser.fail(node, "landmarks", "needs exactly one of 'points' or 'generate'");
  }
  if (points.IsDefined()) {
    parser.list(points, "landmarks.points");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string path = fmt::format("landmarks.points[{}]", i);
      const auto v = parser.numbers(points[i], path, 3, "[x, y, z]");
      if (!s.bounds.contains(v[0], v[1])) parser.fail(points[i], path, "landmarks must lie within bounds");
      s.landmarks.push_back({static_cast<int>(i), Eigen::Vector3d(v[0], v[1], v[2])});
    }
    return;
  }
  parser.check_mapping(generate, "landmarks.generate", {"spacing", "height", "jitter", "seed", "offset"});
  GenerateOptions options;
  if (const YAML::Node n = generate["spacing"]) {
    options.spacing = parser.number(n, "landmarks.generate.spacing");
    if (options.spacing <= 0.0) parser.fail(n, "landmarks.generate.spacing", "must be > 0");
  }
  if (const YAML::Node n = generate["height"]) options.height = parser.number(n, "landmarks.generate.height");
  if (const YAML::Node n = generate["jitter"]) {
    options.jitter = parser.number(n, "landmarks.generate.jitter");
    if (options.jitter < 0.0) parser.fail(n, "landmarks.generate.jitter", "must be >= 0");
  }
  if (const YAML::Node n = generate["seed"]) options.seed = parser.unsigned_integer(n, "landmarks.generate.seed");
  if (const YAML::Node n = generate["offset"]) {
    options.offset = parser.number(n, "landmarks.generate.offset");
    if (options.offset < 0.0) parser.fail(n, "landmarks.generate.offset", "must be >= 0");
  }
  double expected = 0.0;
  for (const Segment& segment : s.all_segments()) expected += (segment.b - segment.a).norm() / options.spacing + 1.0;
  // a map's boundary holds at most one landmark per spacing x spacing square of the map
  if (map) expected += map_extent(*map).width() * map_extent(*map).height() / (options.spacing * options.spacing);
  const YAML::Node at = generate["spacing"] ? generate["spacing"] : generate;
  if (expected > kMaxLandmarks && !map) {
    parser.fail(at, "landmarks.generate.spacing",
                fmt::format("would generate more than {} landmarks", static_cast<int>(kMaxLandmarks)));
  }
  if (map) {
    s.landmarks = map_boundary_landmarks(*map, options.spacing, options.height, options.jitter, options.seed, 0);
    if (s.landmarks.size() > kMaxLandmarks) {
      parser.fail(at, "landmarks.generate.spacing",
                  fmt::format("would generate more than {} landmarks", static_cast<int>(kMaxLandmarks)));
    }
  }
  if (!s.walls.empty() || !s.polygons.empty()) {
    // drawn walls and polygons get theirs too, numbered after the map's (a different seed
    // keeps the two streams apart)
    GenerateOptions drawn = options;
    if (map) drawn.seed = options.seed + 1;
    for (Landmark l : generate_landmarks(s, drawn)) {
      l.id = static_cast<int>(s.landmarks.size());
      s.landmarks.push_back(l);
    }
  }
}

void parse_robots(const ScenarioParser& parser, const YAML::Node& node, Scenario& s) {
  parser.check_mapping(node, "robots",
                       {"starts", "placement", "max_distance", "min_separation", "min_visible_cells",
                        "min_landmarks_seen", "clearance"});
  const YAML::Node starts = node["starts"];
  const YAML::Node placement = node["placement"];
  if (starts.IsDefined() == placement.IsDefined()) {
    parser.fail(node, "robots", "needs exactly one of 'starts' or 'placement'");
  }
  if (starts.IsDefined()) {
    for (const char* key : {"max_distance", "min_separation", "min_visible_cells", "min_landmarks_seen", "clearance"}) {
      if (const YAML::Node n = node[key]) parser.fail(n, std::string("robots.") + key, "applies only with 'placement'");
    }
    parser.list(starts, "robots.starts");
    if (starts.size() == 0) parser.fail(starts, "robots.starts", "needs at least one pose");
    const std::vector<Segment> segments = s.all_segments();
    for (std::size_t i = 0; i < starts.size(); ++i) {
      const std::string path = fmt::format("robots.starts[{}]", i);
      const auto v = parser.numbers(starts[i], path, 3, "[x, y, theta]");
      const Pose2 pose{v[0], v[1], v[2]};
      const Eigen::Vector2d p = pose.position();
      if (!s.bounds.contains(p.x(), p.y())) parser.fail(starts[i], path, "start poses must lie within bounds");
      if (inside_any_polygon(s, p)) parser.fail(starts[i], path, "start poses must not lie inside a solid polygon");
      if (s.map && !s.map->is_free(s.map->geometry.world_to_cell_x(p.x()), s.map->geometry.world_to_cell_y(p.y()))) {
        parser.fail(starts[i], path, "start poses must lie in free space of the map");
      }
      for (const Segment& segment : segments) {
        if (point_segment_distance(p, segment) < kMinStartClearance) {
          parser.fail(starts[i], path, "start poses must be at least 0.3 m from every wall");
        }
      }
      for (const Pose2& other : s.starts) {
        if ((other.position() - p).norm() < kMinStartSeparation) {
          parser.fail(starts[i], path, "start poses must be at least 0.5 m apart");
        }
      }
      s.starts.push_back(pose);
    }
    return;
  }
  if (parser.text(placement, "robots.placement") != "grouped-random") {
    parser.fail(placement, "robots.placement", "must be 'grouped-random'");
  }
  GroupedPlacement g;
  auto positive = [&](const char* key, double& field) {
    if (const YAML::Node n = node[key]) {
      field = parser.number(n, std::string("robots.") + key);
      if (field <= 0.0) parser.fail(n, std::string("robots.") + key, "must be > 0");
    }
  };
  auto non_negative = [&](const char* key, auto& field) {
    if (const YAML::Node n = node[key]) {
      const std::string path = std::string("robots.") + key;
      if constexpr (std::is_same_v<std::remove_reference_t<decltype(field)>, int>) {
        field = parser.integer(n, path);
      } else {
        field = parser.number(n, path);
      }
      if (field < 0) parser.fail(n, path, "must be >= 0");
    }
  };
  positive("max_distance", g.max_distance);
  non_negative("min_separation", g.min_separation);
  non_negative("min_visible_cells", g.min_visible_cells);
  non_negative("min_landmarks_seen", g.min_landmarks_seen);
  non_negative("clearance", g.clearance);
  s.placement = g;
}

// the marker a loaded map scenario's stored text carries, so that the text alone (as a trial
// stores it) still finds a relative map: "# explora map base: DIR"
constexpr const char* kMapBaseMarker = "# explora map base: ";

OccupancyMap load_map(const ScenarioParser& parser, const YAML::Node& node, const std::string& base_dir) {
  const std::string name = parser.text(node, "map");
  if (name.empty()) parser.fail(node, "map", "must name a map.yaml file");
  std::filesystem::path path(name);
  if (path.is_relative() && !base_dir.empty()) path = std::filesystem::path(base_dir) / path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    parser.fail(node, "map", fmt::format("cannot read the map file '{}'", path.lexically_normal().string()));
  }
  return load_ros_map(path.lexically_normal().string());
}

Scenario parse_tree(const ScenarioParser& parser, const YAML::Node& root, Scenario s, const std::string& base_dir) {
  if (!root.IsMap()) parser.fail(root, "", "a scenario must be a YAML mapping");
  parser.check_mapping(root, "", {"name", "bounds", "walls", "polygons", "landmarks", "robots", "defaults", "map"});
  const YAML::Mark top = root.Mark();

  std::optional<OccupancyMap> map;
  if (const YAML::Node node = root["map"]) map = load_map(parser, node, base_dir);

  const YAML::Node name = root["name"];
  if (!name) parser.fail_at(top, "name", "", "is required");
  s.name = parser.text(name, "name");
  if (s.name.empty()) parser.fail(name, "name", "must not be empty");

  const YAML::Node bounds = root["bounds"];
  if (!bounds && !map) parser.fail_at(top, "bounds", "", "is required");
  if (bounds) {
    const auto b = parser.numbers(bounds, "bounds", 4, "[xmin, ymin, xmax, ymax]");
    if (!(b[2] > b[0]) || !(b[3] > b[1])) parser.fail(bounds, "bounds", "xmax must exceed xmin and ymax must exceed ymin");
    // keeps every length and area below overflow, so no later check can be fooled by inf or NaN
    for (double v : b) {
      if (std::abs(v) > kMaxCoordinate) parser.fail(bounds, "bounds", "bounds must lie within +-1e6 m");
    }
    s.bounds = {b[0], b[1], b[2], b[3]};
  }
  if (map) {
    // with a map, bounds crop it (snapped outward to whole cells); without, the map gives them
    if (bounds) {
      *map = crop_map(*map, s.bounds);
      if (map->geometry.width == 0 || map->geometry.height == 0) parser.fail(bounds, "bounds", "must overlap the map");
    }
    const Bounds extent = map_extent(*map);
    for (double v : {extent.xmin, extent.ymin, extent.xmax, extent.ymax}) {
      if (std::abs(v) > kMaxCoordinate) parser.fail(root["map"], "map", "the map must lie within +-1e6 m");
    }
    s.bounds = extent;
    if (std::none_of(map->cells.begin(), map->cells.end(), [](std::int8_t v) { return v == kMapFree; })) {
      parser.fail(bounds ? bounds : root["map"], bounds ? "bounds" : "map", "the map (within bounds) has no free cell");
    }
  }

  if (const YAML::Node walls = root["walls"]) {
    parser.list(walls, "walls");
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const std::string path = fmt::format("walls[{}]", i);
      const auto v = parser.numbers(walls[i], path, 4, "[x1, y1, x2, y2]");
      const Segment wall{{v[0], v[1]}, {v[2], v[3]}};
      if ((wall.b - wall.a).norm() < kMinWallLength) parser.fail(walls[i], path, "a wall must have non-zero length");
      if (!s.bounds.contains(v[0], v[1]) || !s.bounds.contains(v[2], v[3])) {
        parser.fail(walls[i], path, "wall endpoints must lie within bounds");
      }
      s.walls.push_back(wall);
    }
  }

  if (const YAML::Node polygons = root["polygons"]) {
    parser.list(polygons, "polygons");
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      const std::string path = fmt::format("polygons[{}]", i);
      const YAML::Node& node = polygons[i];
      if (!node.IsSequence() || node.size() < 3) parser.fail(node, path, "a polygon needs a list of at least 3 [x, y] points");
      std::vector<Eigen::Vector2d> polygon;
      for (std::size_t j = 0; j < node.size(); ++j) {
        const std::string point_path = fmt::format("{}[{}]", path, j);
        const auto v = parser.numbers(node[j], point_path, 2, "[x, y]");
        if (!s.bounds.contains(v[0], v[1])) parser.fail(node[j], point_path, "polygon points must lie within bounds");
        polygon.emplace_back(v[0], v[1]);
      }
      if (std::abs(twice_signed_area(polygon)) / 2.0 < kMinPolygonArea) {
        parser.fail(node, path, "a polygon must have non-zero area");
      }
      for (std::size_t j = 0; j < polygon.size(); ++j) {
        // a repeated point would give a zero-length edge and no outward normal
        if ((polygon[(j + 1) % polygon.size()] - polygon[j]).norm() < kMinWallLength) {
          parser.fail(node, path, "consecutive polygon points must differ");
        }
      }
      s.polygons.push_back(std::move(polygon));
    }
  }

  if (s.walls.empty() && s.polygons.empty() && !map) {
    parser.fail_at(top, "", "", "a scenario needs at least one wall or polygon (or a map)");
  }

  if (const YAML::Node landmarks = root["landmarks"]) parse_landmarks(parser, landmarks, s, map ? &*map : nullptr);
  if (map) {
    const std::vector<Segment> map_walls = map_boundary_walls(*map);
    s.walls.insert(s.walls.end(), map_walls.begin(), map_walls.end());
    s.map_wall_count = map_walls.size();
    s.map = std::make_shared<const OccupancyMap>(std::move(*map));
  }

  const YAML::Node robots = root["robots"];
  if (!robots) parser.fail_at(top, "robots", "", "is required");
  parse_robots(parser, robots, s);

  if (const YAML::Node defaults = root["defaults"]) {
    if (!defaults.IsMap()) parser.fail(defaults, "defaults", "must be a mapping");
    s.defaults_yaml = YAML::Dump(defaults);
  }
  return s;
}

std::string read_file(const std::string& path, bool* ok) {
  *ok = false;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return "";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return "";
  *ok = true;
  return text.str();
}

}  // namespace

std::vector<Segment> Scenario::all_segments() const {
  std::vector<Segment> segments = walls;
  for (const auto& polygon : polygons) {
    for (std::size_t i = 0; i < polygon.size(); ++i) segments.push_back({polygon[i], polygon[(i + 1) % polygon.size()]});
  }
  return segments;
}

Bounds Scenario::extent() const {
  Bounds e = bounds;
  auto take_in = [&e](double x, double y) {
    e.xmin = std::min(e.xmin, x);
    e.ymin = std::min(e.ymin, y);
    e.xmax = std::max(e.xmax, x);
    e.ymax = std::max(e.ymax, y);
  };
  for (const Segment& s : all_segments()) {
    take_in(s.a.x(), s.a.y());
    take_in(s.b.x(), s.b.y());
  }
  for (const Landmark& l : landmarks) take_in(l.position.x(), l.position.y());
  return e;
}

Scenario parse_scenario(const std::string& text, const std::string& path_for_errors) {
  const ScenarioParser parser(path_for_errors);
  Scenario s;
  s.source_path = path_for_errors;
  s.content = text;
  s.content_hash = fmt::format("{:016x}", fnv1a64(text.data(), text.size()));
  // where a relative map path points: the file's directory, else the one recorded in the text
  std::string base_dir;
  std::string own_text = text;  // the text without the recorded directory
  std::error_code ec;
  if (const std::size_t at = text.rfind(kMapBaseMarker); at != std::string::npos && (at == 0 || text[at - 1] == '\n')) {
    const std::size_t start = at + std::strlen(kMapBaseMarker);
    const std::size_t end = text.find('\n', start);
    base_dir = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    own_text = text.substr(0, at);
  }
  if (std::filesystem::is_regular_file(path_for_errors, ec)) {
    base_dir = std::filesystem::absolute(std::filesystem::path(path_for_errors), ec).parent_path().string();
  }
  if (base_dir.empty()) base_dir = std::filesystem::current_path(ec).string();
  try {
    Scenario out = parse_tree(parser, YAML::Load(text), std::move(s), base_dir);
    if (out.map) {
      // the world depends on the map's bytes too; its location on disk must not matter
      const std::uint64_t h = fnv1a64(own_text.data(), own_text.size());
      out.content_hash = fmt::format("{:016x}", fnv1a64(out.map->digest.data(), out.map->digest.size(), h));
      if (!base_dir.empty()) {
        out.content = own_text + (own_text.empty() || own_text.back() == '\n' ? "" : "\n") + kMapBaseMarker + base_dir + "\n";
      }
    }
    return out;
  } catch (const YAML::ParserException& e) {
    throw InputError(parser.where(e.mark), "YAML syntax: " + e.msg);
  } catch (const YAML::Exception& e) {
    // a conversion or lookup the checks above did not foresee: still the file's fault
    throw InputError(parser.where(e.mark), "YAML: " + e.msg);
  }
}

std::string bundled_scenario_dir() {
  if (const char* dir = std::getenv("EXPLORA_SCENARIO_DIR"); dir != nullptr && *dir != '\0') return dir;
  return EXPLORA_SCENARIO_DIR;
}

std::vector<std::string> bundled_scenario_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(bundled_scenario_dir(), ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".yaml" && it->is_regular_file(ec)) names.push_back(it->path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

Scenario load_scenario(const std::string& path_or_name) {
  if (std::filesystem::path(path_or_name).extension() == ".map") {
    // the original tool's format, converted on the fly (explora scenario import writes it out)
    return parse_scenario(import_map_file(path_or_name).yaml, path_or_name);
  }
  const bool bare = path_or_name.find('/') == std::string::npos && !std::filesystem::path(path_or_name).has_extension();
  const std::string path = bare ? (std::filesystem::path(bundled_scenario_dir()) / (path_or_name + ".yaml")).string()
                                : path_or_name;
  bool ok = false;
  const std::string text = read_file(path, &ok);
  if (!ok) {
    std::string rule = "cannot read file";
    if (bare) {
      std::string names;
      for (const std::string& n : bundled_scenario_names()) names += (names.empty() ? "" : ", ") + n;
      rule += fmt::format(" (no bundled scenario '{}'; bundled: {})", path_or_name, names.empty() ? "none" : names);
    }
    throw InputError({path, 0, 0}, rule);
  }
  return parse_scenario(text, path);
}

}  // namespace explora
