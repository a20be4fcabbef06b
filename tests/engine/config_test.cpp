#include "explora/config.h"

#include <gtest/gtest.h>

#include <cctype>
#include <limits>

namespace explora {
namespace {

TEST(Config, DefaultsAreValid) {
  TrialConfig config;
  Validator check;
  config.validate(check);
  for (const auto& i : check.issues()) ADD_FAILURE() << i.field << " = " << i.value << ": " << i.rule;
  EXPECT_TRUE(check.ok());
}

TEST(Config, TheStepCapGrowsWithTheReachableAreaAboveTheLeastCap) {
  SimulationConfig sim;  // 20 s per m^2, 0.5 s steps: 40 steps per m^2
  EXPECT_EQ(sim.step_cap(100.0), 20000) << "a small world keeps the least cap";
  EXPECT_EQ(sim.step_cap(500.0), 20000);
  EXPECT_EQ(sim.step_cap(1068.2), 42728) << "the whole Willow floor: 21 364 s";
  sim.step_cap_s_per_m2 = 5.0;
  EXPECT_EQ(sim.step_cap(1068.2), 20000);
  sim.max_steps = 300;
  EXPECT_EQ(sim.step_cap(1068.2), 300) << "a cap set is the cap";
  sim.max_steps = 0;
  sim.step_cap_s_per_m2 = 1e12;
  EXPECT_EQ(sim.step_cap(1e6), std::numeric_limits<int>::max()) << "no overflow";
}

TEST(Config, DefaultsMatchTheReferenceTable) {
  // reference section 6, the original tool's defaults
  const TrialConfig c;
  EXPECT_EQ(c.simulation.dt, 0.5);
  EXPECT_EQ(c.simulation.step_cap(0.0), 20000);  // the reference's cap: a bundled world's
  EXPECT_EQ(c.robot.v_max, 0.35);
  EXPECT_EQ(c.robot.w_max, 0.25);
  EXPECT_EQ(c.odometry.alpha1, 0.04);
  EXPECT_EQ(c.laser.beams, 300);
  EXPECT_EQ(c.laser.range_max, 6.0);
  EXPECT_EQ(c.camera.focal_px, 300.0);
  EXPECT_EQ(c.camera.baseline, 0.1);
  EXPECT_EQ(c.grid.resolution, 0.1);
  EXPECT_EQ(c.planner.replanning_period, 15.0);
  EXPECT_EQ(c.planner.path_cost.inflate_cells, 3);
  EXPECT_EQ(c.planner.cluster_min_size, 6);
}

TEST(Config, YamlOverridesOnlyTheGivenFields) {
  TrialConfig c;
  apply_config_yaml(c, "robots: 3\nlaser:\n  beams: 180\n  range_max: 8\nrobot:\n  footprint: [-0.2, 0.2, 0.2, 0.2, 0.2, -0.2]\n",
                    "test.yaml");
  EXPECT_EQ(c.robots, 3);
  EXPECT_EQ(c.laser.beams, 180);
  EXPECT_EQ(c.laser.range_max, 8.0);
  EXPECT_EQ(c.laser.sigma, 0.1);  // untouched
  EXPECT_EQ(c.robot.footprint.size(), 6u);
}

TEST(Config, UnknownKeyNamesFileLineColumnAndKnownKeys) {
  TrialConfig c;
  try {
    apply_config_yaml(c, "robots: 2\nlaser:\n  beams: 10\n  bemas: 3\n", "cfg.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "cfg.yaml");
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.where().column, 3);
    EXPECT_EQ(e.key(), "laser.bemas");
    EXPECT_EQ(e.value(), "3");
    EXPECT_NE(e.rule().find("unknown key"), std::string::npos);
    EXPECT_NE(e.rule().find("beams"), std::string::npos);
  }
}

TEST(Config, WrongTypeIsRefused) {
  TrialConfig c;
  try {
    apply_config_yaml(c, "laser:\n  beams: many\n", "cfg.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "laser.beams");
    EXPECT_EQ(e.value(), "many");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_NE(std::string(e.what()).find("must be an integer"), std::string::npos);
  }
  EXPECT_THROW(apply_config_yaml(c, "laser: 3\n", "cfg.yaml"), InputError);
  EXPECT_THROW(apply_config_yaml(c, "robot:\n  footprint: [1, x]\n", "cfg.yaml"), InputError);
  EXPECT_THROW(apply_config_yaml(c, "seed: -4\n", "cfg.yaml"), InputError);
  EXPECT_THROW(apply_config_yaml(c, "laser: {beams: [\n", "cfg.yaml"), InputError);  // syntax
}

TEST(Config, OverridesReachNestedFields) {
  TrialConfig c;
  apply_config_override(c, "planner.path_cost.inflate_cells=5");
  apply_config_override(c, "odometry.noise_form=variance");
  apply_config_override(c, "robot.footprint=[-0.1, 0.1, 0.1, 0.1, 0.1, -0.1]");
  EXPECT_EQ(c.planner.path_cost.inflate_cells, 5);
  EXPECT_EQ(c.odometry.noise_form, "variance");
  EXPECT_EQ(c.robot.footprint.size(), 6u);
  try {
    apply_config_override(c, "laser.beamz=3");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "--set");
    EXPECT_EQ(e.key(), "laser.beamz");
  }
  EXPECT_THROW(apply_config_override(c, "no-equals-sign"), InputError);
  EXPECT_THROW(apply_config_override(c, "laser..beams=3"), InputError);
}

TEST(Config, ValidationLocatesTheFieldThroughProvenance) {
  TrialConfig c;
  ConfigProvenance where;
  apply_config_yaml(c, "simulation:\n  dt: -1\n", "bad.yaml", &where);
  try {
    validate_config(c, where);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "bad.yaml");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.key(), "simulation.dt");
    EXPECT_EQ(e.value(), "-1");
    EXPECT_EQ(e.rule(), "must be > 0");
  }
  TrialConfig d;
  d.planner.name = "no-such-strategy";
  EXPECT_THROW(validate_config(d), InputError);
  d = TrialConfig{};
  d.slam.backend = "magic";
  EXPECT_THROW(validate_config(d), InputError);
}

TEST(Config, JsonRoundTripKeepsEveryField) {
  TrialConfig c;
  c.robots = 4;
  c.seed = 0xfedcba9876543210ULL;  // above 2^63: must survive as unsigned
  c.laser.sigma = 0.123456789012345;
  c.odometry.noise_form = "variance";
  c.robot.footprint = {-1, 1, 1, 1, 0, -1};
  const auto json = config_to_json(c);
  const TrialConfig back = config_from_json(json);
  EXPECT_EQ(config_to_json(back).dump(), json.dump());
  EXPECT_EQ(back.seed, c.seed);
  EXPECT_EQ(back.laser.sigma, c.laser.sigma);
}

TEST(Config, DescribeListsEveryFieldWithUnits) {
  const auto fields = describe_config(TrialConfig{});
  bool found = false;
  for (const auto& f : fields) {
    EXPECT_FALSE(f.doc.empty()) << f.path;
    if (f.path == "planner.path_cost.inflate_cells") {
      found = true;
      EXPECT_EQ(f.type, "int");
      EXPECT_EQ(f.value, "3");
      EXPECT_EQ(f.unit, "cells");
    }
  }
  EXPECT_TRUE(found);
  EXPECT_GT(fields.size(), 60u);
}


// The bad-input corpus of the configuration: each text, applied and validated as `explora run
// --config` does, must give exactly this message (file, line, column, key, value, rule).
struct BadConfig {
  const char* yaml;
  const char* message;  // the whole what(), or its beginning when it ends in "..."
};

// the YAML on one line, letters, digits and a few marks kept, so that ctest's names are the same
// in every run (not the struct's bytes, which hold pointers) and need no quoting in CMake
void PrintTo(const BadConfig& c, std::ostream* os) {
  for (const char* p = c.yaml; *p; ++p) {
    const char ch = *p;
    *os << (std::isalnum(static_cast<unsigned char>(ch)) || ch == ' ' || ch == '.' || ch == ':' || ch == '-' ? ch : '_');
  }
}

class BadConfigCorpus : public ::testing::TestWithParam<BadConfig> {};

TEST_P(BadConfigCorpus, GivesExactlyItsMessage) {
  const BadConfig& c = GetParam();
  std::string what = "(accepted)";
  try {
    TrialConfig config;
    ConfigProvenance where;
    apply_config_yaml(config, c.yaml, "c.yaml", &where);
    validate_config(config, where);
  } catch (const InputError& e) {
    what = e.what();
  }
  std::string expected = c.message;
  if (expected.size() > 3 && expected.compare(expected.size() - 3, 3, "...") == 0) {
    expected.resize(expected.size() - 3);
    EXPECT_EQ(what.substr(0, expected.size()), expected) << c.yaml;
  } else {
    EXPECT_EQ(what, expected) << c.yaml;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Config, BadConfigCorpus,
    ::testing::Values(
        BadConfig{"robots: two\n", "c.yaml:1:9: key 'robots' = 'two': must be an integer"},
        BadConfig{"seed: -4\n", "c.yaml:1:7: key 'seed' = '-4': must be a non-negative integer"},
        BadConfig{"simulation:\n  max_steps: 99999999999\n",
                  "c.yaml:2:14: key 'simulation.max_steps' = '99999999999': integer out of range"},
        BadConfig{"laser:\n  range_max: .inf\n", "c.yaml:2:14: key 'laser.range_max' = '.inf': must be a finite number"},
        BadConfig{"laser:\n  range_max: [1, 2]\n", "c.yaml:2:14: key 'laser.range_max' = '[1, 2]': must be a number"},
        BadConfig{"recording:\n  robot_steps: maybe\n",
                  "c.yaml:2:16: key 'recording.robot_steps' = 'maybe': must be true or false"},
        BadConfig{"robot:\n  footprint: [0, 0, 1, x]\n", "c.yaml:2:24: key 'robot.footprint[3]' = 'x': must be a number"},
        BadConfig{"planner:\n  name: [a, b]\n", "c.yaml:2:9: key 'planner.name' = '[a, b]': must be a string"},
        BadConfig{"laser:\n  bemas: 3\n", "c.yaml:2:3: key 'laser.bemas' = '3': unknown key; known keys here: ..."},
        BadConfig{"laser: 3\n", "c.yaml:1:8: key 'laser' = '3': ..."},
        BadConfig{"laser: {beams: [\n", "c.yaml:..."},
        BadConfig{"simulation:\n  dt: 0\n", "c.yaml:2:7: key 'simulation.dt' = '0': must be > 0"},
        BadConfig{"planner:\n  name: teleport\n",
                  "c.yaml:2:9: key 'planner.name' = 'teleport': must be one of: coordinated, cost-utility, ..."},
        BadConfig{"slam:\n  backend: ekf\n  ekf:\n    association: psychic\n",
                  "c.yaml:4:18: key 'slam.ekf.association' = 'psychic': must be one of: appearance, known, nn, jcbb"},
        BadConfig{"slam:\n  ekf:\n    landmark_init: exact\n",
                  "c.yaml:3:20: key 'slam.ekf.landmark_init' = 'exact': must be one of: unscented, linear"},
        BadConfig{"grid:\n  release_min_share: -0.1\n",
                  "c.yaml:2:22: key 'grid.release_min_share' = '-0.1': must be >= 0"}));

}  // namespace
}  // namespace explora
