// A scenario: the world a trial runs in, as the user authored it (scenarios/*.yaml). Immutable
// once loaded; the simulator compiles it into a World (truth grid, ray-casting index).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "explora/geometry.h"
#include "explora/ros_map.h"

namespace YAML { class Node; }

namespace explora {

/// A 3D point landmark with its true identity.
struct Landmark {
  int id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

/// The grouped random placement of reference 1.1.
struct GroupedPlacement {
  double max_distance = 6.0;   // m, other robots within this distance of robot 0; typically 6
  double min_separation = 0.85;  // m, between any two robots; typically 0.85
  int min_visible_cells = 30;  // robot 0's cell must see this many free cells within max_distance
  int min_landmarks_seen = 4;  // headings are redrawn until each robot's camera sees this many
  double clearance = 0.4;      // m, free space required around each start; typically 0.4
};

struct Scenario {
  std::string name;
  std::string source_path;   // file it came from ("<text>" when parsed from a string)
  std::string content;       // exact text it was parsed from
  std::string content_hash;  // 16 hex digits, FNV-1a of content; part of every trial id
  Bounds bounds;
  std::vector<Segment> walls;                            // free-standing segments
  std::vector<std::vector<Eigen::Vector2d>> polygons;    // closed, solid obstacles
  std::vector<Landmark> landmarks;                       // listed or generated, ids unique
  std::vector<Pose2> starts;                             // fixed start poses (may be empty)
  std::optional<GroupedPlacement> placement;             // random grouped placement instead
  // raw YAML text of the `defaults:` map (robot/sensor settings), applied under the configuration
  std::string defaults_yaml;
  // the ROS map the world comes from (`map:`), cropped to bounds; null for drawn worlds. Its
  // boundary walls are in `walls` (after the drawn ones) and the World stamps its non-free cells.
  std::shared_ptr<const OccupancyMap> map;
  std::size_t map_wall_count = 0;  // the last this many `walls` are the map's boundary walls

  /// Every wall segment: the free-standing ones plus the edges of each polygon.
  std::vector<Segment> all_segments() const;
  /// The bounds grown to take in every wall and every landmark (walls and landmarks may lie
  /// outside the bounds the robots are kept in): what the ray-casting index must span.
  Bounds extent() const;
};

/// Parses and validates a scenario. `path_for_errors` names the source in messages; a relative
/// `map:` path resolves against its directory when it names a file, else against the directory
/// recorded in the text by an earlier load (docs/maps.md), else against the working directory.
/// Throws InputError naming file, line, column, key, value and rule on any problem.
Scenario parse_scenario(const std::string& text, const std::string& path_for_errors);

/// Reads and parses a scenario file. A bare name ("small") resolves to a bundled scenario.
Scenario load_scenario(const std::string& path_or_name);

/// The directory holding the bundled scenarios, and their names.
std::string bundled_scenario_dir();
std::vector<std::string> bundled_scenario_names();

/// Start poses for a team of `robots`: the first `robots` fixed starts, or the grouped random
/// placement drawn from `rng` over the world's free space. Throws InputError when the scenario has
/// fewer fixed starts than robots or placement fails.
class World;
class Rng;
struct RobotConfig;
struct CameraConfig;
std::vector<Pose2> choose_start_poses(const Scenario& scenario, const World& world, int robots,
                                      const RobotConfig& robot, const CameraConfig& camera, Rng& rng);

}  // namespace explora
