// The full configuration of one trial. Every field has a default; a scenario's `defaults:`,
// a config YAML file and `--set key.path=value` overrides apply on top, in that order.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "explora/appearance.h"
#include "explora/comms.h"
#include "explora/controller.h"
#include "explora/error.h"
#include "explora/laser.h"
#include "explora/occupancy_grid.h"
#include "explora/planner_config.h"
#include "explora/robot.h"
#include "explora/slam.h"
#include "explora/stereo_camera.h"
#include "explora/validator.h"

namespace explora {

struct SimulationConfig {
  double dt = 0.5;            // s per simulation step; typically 0.5
  int max_steps = 0;          // step cap; 0 = from the reachable area (step_cap_s_per_m2); typically 0
  // s of simulated time per m^2 of reachable free space that the automatic cap allows, and never
  // less than 20 000 steps (10 000 s at 0.5 s, the fixed cap of before); typically 20
  double step_cap_s_per_m2 = 20.0;
  double stuck_time = 300.0;  // s, a robot that moved less than stuck_distance in this long is stuck
  double stuck_distance = 0.2;  // m; typically 0.2

  template <class V> void visit(V& v) {
    v.field("dt", dt, "s", "simulation step");
    v.field("max_steps", max_steps, "steps", "step cap (0 = from the reachable area)");
    v.field("step_cap_s_per_m2", step_cap_s_per_m2, "s/m^2",
            "automatic cap: simulated time per m^2 of reachable free space (at least 20 000 steps)");
    v.field("stuck_time", stuck_time, "s", "window of the stuck detector (waits for a retry the planner has timed do not count)");
    v.field("stuck_distance", stuck_distance, "m", "least motion in that window");
  }
  void validate(Validator& check) const;
  /// The step cap of a trial whose reachable free space is `reachable_m2`.
  int step_cap(double reachable_m2) const;
};

struct RecordingConfig {
  int grid_every = 40;        // steps between occupancy-grid snapshots (and the final one); typically 40
  bool robot_steps = true;    // one row per robot per step
  bool landmarks = true;      // final landmark estimates

  template <class V> void visit(V& v) {
    v.field("grid_every", grid_every, "steps", "steps between grid snapshots (0 = final only)");
    v.field("robot_steps", robot_steps, "", "record one row per robot per step");
    v.field("landmarks", landmarks, "", "record the final landmark estimates");
  }
  void validate(Validator& check) const;
};

struct TrialConfig {
  int robots = 1;              // team size; typically 1-5
  std::uint64_t seed = 1;      // root of every random stream of the trial
  SimulationConfig simulation;
  RobotConfig robot;
  OdometryConfig odometry;
  LaserConfig laser;
  CameraConfig camera;
  AppearanceConfig appearance;
  GridConfig grid;
  PlannerConfig planner;
  ControllerConfig controller;
  SlamConfig slam;
  CommsConfig comms;
  RecordingConfig recording;

  template <class V> void visit(V& v) {
    v.field("robots", robots, "count", "team size");
    v.field("seed", seed, "", "root seed of the trial's random streams");
    v.section("simulation", simulation);
    v.section("robot", robot);
    v.section("odometry", odometry);
    v.section("laser", laser);
    v.section("camera", camera);
    v.section("appearance", appearance);
    v.section("grid", grid);
    v.section("planner", planner);
    v.section("controller", controller);
    v.section("slam", slam);
    v.section("comms", comms);
    v.section("recording", recording);
  }
  void validate(Validator& check) const;
};

/// Where each field's value came from (dotted path -> location), for error messages.
using ConfigProvenance = std::map<std::string, SourceLocation>;

/// Applies a YAML mapping (a config file, or a scenario's defaults) onto config. Missing keys
/// keep their values; unknown keys and wrong types throw InputError with file/line/column.
void apply_config_yaml(TrialConfig& config, const std::string& yaml_text, const std::string& source_name,
                       ConfigProvenance* provenance = nullptr);
/// Applies one `key.path=value` override; the value is read as YAML (so lists work: `[1, 2]`).
void apply_config_override(TrialConfig& config, const std::string& assignment,
                           ConfigProvenance* provenance = nullptr);
struct Scenario;
/// Applies a scenario's `defaults:` map (robot and sensor settings) onto config.
void apply_scenario_defaults(TrialConfig& config, const Scenario& scenario);

/// Throws InputError for the first broken rule, located through provenance when known.
void validate_config(const TrialConfig& config, const ConfigProvenance& provenance = {});

/// The configuration as JSON: every field, in visiting order. This is what each trial stores.
nlohmann::ordered_json config_to_json(const TrialConfig& config);
/// Reads a configuration back from config_to_json's output (unknown keys throw InputError).
TrialConfig config_from_json(const nlohmann::json& json);

/// One field of the configuration, for `explora list` and the docs.
struct ConfigFieldInfo {
  std::string path;   // dotted
  std::string type;   // bool, int, uint, double, string, list
  std::string value;  // current value as text
  std::string unit;
  std::string doc;
};
std::vector<ConfigFieldInfo> describe_config(const TrialConfig& config);

}  // namespace explora
