// A strategy written outside the library, registered by name and run in a campaign beside a
// built-in one. "turn-in-place" spins every robot for a while (the laser sweeps the start area),
// then ends the exploration: a deliberately tiny Planner showing the seam (docs/extending.md),
// with its own settings (planner.turn_in_place.*), registered with it.
//   custom_strategy DB
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "explora/campaign.h"
#include "explora/planner.h"
#include "explora/store.h"

namespace {

struct TurnInPlaceConfig {
  double spin_time = 20.0;  // s, how long the robots turn; typically 20 (a full turn or more)
  double turn_rate = 0.5;   // rad/s; typically 0.5

  template <class V> void visit(V& v) {
    v.field("spin_time", spin_time, "s", "how long the robots turn before the exploration ends");
    v.field("turn_rate", turn_rate, "rad/s", "turn rate while spinning");
  }
  void validate(explora::Validator& check) const {
    check.gt("spin_time", spin_time, 0.0);
    check.gt("turn_rate", turn_rate, 0.0);
  }
};

class TurnInPlace : public explora::Planner {
 public:
  explicit TurnInPlace(const TurnInPlaceConfig& config) : config_(config) {}
  void plan(const explora::TeamView& view, explora::Comms&, std::vector<explora::RobotDirective>& directives,
            std::vector<explora::Event>& events) override {
    for (explora::RobotDirective& d : directives) {
      d.mode = explora::RobotDirective::Mode::kVelocity;
      d.velocity = {0.0, config_.turn_rate};
      d.behaviour = "spin";
    }
    if (view.time >= config_.spin_time && !finished_) {
      for (explora::RobotDirective& d : directives) d.mode = explora::RobotDirective::Mode::kIdle;
      events.push_back(explora::make_event(view.step, -1, "END", {{"reason", "spun"}}));
      finished_ = true;
    }
  }
  bool finished() const override { return finished_; }

 private:
  TurnInPlaceConfig config_;
  bool finished_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: custom_strategy DB\n");
    return 2;
  }
  explora::register_planner({"turn-in-place", "spin in place, then stop (an example from outside the library)",
                             [](const explora::TrialConfig& config) {
                               return std::make_unique<TurnInPlace>(config.planner.settings<TurnInPlaceConfig>());
                             },
                             {},
                             "turn_in_place",
                             std::make_shared<explora::SettingsOf<TurnInPlaceConfig>>()});
  // the strategy's settings work like a built-in one's: here a one-value sweep shortens the spin
  const explora::Campaign campaign = explora::parse_campaign(
      "name: example\nscenarios: [small]\nplanners: [turn-in-place, nearest-frontier]\nslam: [none]\n"
      "robots: [1]\nseeds: [1]\nsweep: {planner.turn_in_place.spin_time: [12]}\n",
      "<example>", ".");
  const std::vector<explora::TrialSpec> specs = explora::expand_campaign(campaign);
  explora::CampaignRunOptions options;
  options.db_path = argv[1];
  options.jobs = 1;
  const explora::CampaignRunResult result = explora::run_campaign(specs, options);
  const auto store = explora::Store::open(argv[1], explora::OpenMode::kReadOnly);
  for (const explora::StoredTrial& t : store->trials()) {
    std::printf("%s %s %s %d steps\n", t.trial_id.c_str(), t.planner.c_str(), t.status.c_str(), t.steps);
  }
  return result.complete() && result.error_messages.empty() ? 0 : 1;
}
