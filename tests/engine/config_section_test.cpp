// A strategy's or back end's own settings come with its registration (PlannerRegistration::
// settings, SlamRegistration::settings): every path of the configuration (YAML, `--set`, stored
// JSON, `explora list`, validation) serves them without PlannerConfig or SlamConfig naming it,
// and copies of a configuration are independent.
#include "explora/config_section.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "explora/config.h"
#include "explora/planner.h"
#include "explora/planners/market.h"
#include "explora/planners/reactive.h"
#include "explora/slam.h"
#include "explora/slam/ekf.h"
#include "explora/slam/pf.h"

namespace explora {
namespace {

struct WanderConfig {
  double leg_length = 4.0;  // m; typically 4
  BehaviourGain push{1.0, 2.0};
  template <class V> void visit(V& v) {
    v.field("leg_length", leg_length, "m", "length of one leg of the walk");
    v.section("push", push);
  }
  void validate(Validator& check) const {
    check.gt("leg_length", leg_length, 0.0);
    Validator p = check.nested("push");
    push.validate(p);
  }
};

class Idle final : public Planner {
 public:
  void plan(const TeamView&, Comms&, std::vector<RobotDirective>&, std::vector<Event>&) override {}
  bool finished() const override { return true; }
};

void register_wander() {
  register_planner({"test-wander", "a strategy with its own settings (test)",
                    [](const TrialConfig&) { return std::make_unique<Idle>(); }, {}, "wander",
                    std::make_shared<SettingsOf<WanderConfig>>()});
}

TEST(StrategySettings, BuiltInSectionsKeepTheirOrderAndDefaults) {
  const TrialConfig c;
  EXPECT_EQ(c.planner.settings<MarketConfig>().auction_steps, 5);
  EXPECT_DOUBLE_EQ(c.planner.settings<ReactiveConfig>().avoid_obstacles.weight, 100.0);
  const nlohmann::ordered_json j = config_to_json(c);
  std::vector<std::string> keys;
  for (const auto& item : j["planner"].items())
    if (item.value().is_object()) keys.push_back(item.key());
  // the order of the stored JSON (and so of every trial id) before the settings left PlannerConfig
  EXPECT_EQ(keys, (std::vector<std::string>{"path_cost", "cost_utility", "coordinated", "market", "reactive",
                                            "integrated", "hybrid"}));
}

TEST(StrategySettings, ARegisteredSectionIsLoadedSetStoredListedAndValidated) {
  register_wander();
  TrialConfig c;
  EXPECT_DOUBLE_EQ(c.planner.settings<WanderConfig>().leg_length, 4.0);
  apply_config_yaml(c, "planner:\n  wander:\n    leg_length: 7.5\n", "wander.yaml");
  apply_config_override(c, "planner.wander.push.sigma=3");
  EXPECT_DOUBLE_EQ(c.planner.settings<WanderConfig>().leg_length, 7.5);
  EXPECT_DOUBLE_EQ(c.planner.settings<WanderConfig>().push.sigma, 3.0);

  const nlohmann::ordered_json j = config_to_json(c);
  EXPECT_DOUBLE_EQ(j["planner"]["wander"]["leg_length"].get<double>(), 7.5);
  const TrialConfig back = config_from_json(nlohmann::json::parse(j.dump()));
  EXPECT_DOUBLE_EQ(back.planner.settings<WanderConfig>().push.sigma, 3.0);

  bool listed = false;
  for (const ConfigFieldInfo& f : describe_config(c))
    listed = listed || (f.path == "planner.wander.leg_length" && f.unit == "m" && f.value == "7.5");
  EXPECT_TRUE(listed);

  try {
    apply_config_yaml(c, "planner:\n  wander:\n    leg_lenght: 1\n", "typo.yaml");
    ADD_FAILURE() << "an unknown key of the section was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "planner.wander.leg_lenght");
    EXPECT_NE(std::string(e.what()).find("leg_length"), std::string::npos) << e.what();
  }
  c.planner.settings<WanderConfig>().leg_length = -1.0;
  try {
    validate_config(c);
    ADD_FAILURE() << "a negative leg length was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "planner.wander.leg_length");
  }
}

TEST(BackendSettings, BuiltInSectionsKeepTheirOrderAndARegisteredOneJoins) {
  TrialConfig c;
  std::vector<std::string> keys;
  const nlohmann::ordered_json j = config_to_json(c);
  for (const auto& item : j["slam"].items())
    if (item.value().is_object()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"ekf", "pf"}));
  EXPECT_EQ(c.slam.settings<EkfConfig>().association, "appearance");
  EXPECT_EQ(c.slam.settings<PfConfig>().particles, 100);

  register_slam_backend({"test-dead-reckoning", "a back end with its own settings (test)",
                         [](const TrialConfig&) -> std::unique_ptr<SlamBackend> { return nullptr; }, {}, "dead_reckoning",
                         std::make_shared<SettingsOf<WanderConfig>>()});
  TrialConfig d;
  apply_config_override(d, "slam.dead_reckoning.leg_length=2");
  EXPECT_DOUBLE_EQ(d.slam.settings<WanderConfig>().leg_length, 2.0);
  EXPECT_DOUBLE_EQ(config_to_json(d)["slam"]["dead_reckoning"]["leg_length"].get<double>(), 2.0);
}

TEST(StrategySettings, AKeyThatCannotBeToldApartIsRefusedAtRegistration) {
  const auto with_key = [](const std::string& name, const std::string& key) {
    return PlannerRegistration{name, "test", [](const TrialConfig&) { return std::make_unique<Idle>(); }, {}, key,
                               std::make_shared<SettingsOf<WanderConfig>>()};
  };
  EXPECT_THROW(register_planner(with_key("test-a", "")), std::invalid_argument);
  EXPECT_THROW(register_planner(with_key("test-b", "path_cost")), std::invalid_argument);          // a shared field
  EXPECT_THROW(register_planner(with_key("test-c", "replanning_period")), std::invalid_argument);
  EXPECT_THROW(register_planner(with_key("test-d", "market")), std::invalid_argument);             // market's own
  for (const PlannerRegistration& r : planners())  // a refused registration leaves nothing behind
    EXPECT_TRUE(r.name != "test-a" && r.name != "test-b" && r.name != "test-c" && r.name != "test-d") << r.name;
  EXPECT_NO_THROW(register_planner(with_key("test-f", "stroll")));
  EXPECT_NO_THROW(register_planner(with_key("test-f", "stroll")));  // a strategy replacing itself keeps its key
  EXPECT_THROW(register_slam_backend({"test-e", "test", nullptr, {}, "backend", std::make_shared<SettingsOf<WanderConfig>>()}),
               std::invalid_argument);
}

TEST(StrategySettings, CopiesAreIndependent) {
  TrialConfig a;
  TrialConfig b = a;
  b.planner.settings<MarketConfig>().auction_steps = 9;
  EXPECT_EQ(a.planner.settings<MarketConfig>().auction_steps, 5);
  a = b;
  b.planner.settings<MarketConfig>().auction_steps = 2;
  EXPECT_EQ(a.planner.settings<MarketConfig>().auction_steps, 9);
}

struct UnregisteredConfig {
  template <class V> void visit(V&) {}
  void validate(Validator&) const {}
};

TEST(StrategySettings, SettingsNoStrategyRegisteredAreALogicError) {
  const TrialConfig c;
  EXPECT_THROW(c.planner.settings<UnregisteredConfig>(), std::logic_error);
}

}  // namespace
}  // namespace explora
