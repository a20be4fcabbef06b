// A strategy written outside the library, registered by name and run in a campaign beside a
// built-in one. "turn-in-place" spins every robot for a while (the laser sweeps the start area),
// then ends the exploration: a deliberately tiny Planner showing the seam (docs/extending.md).
//   custom_strategy DB
#include <cstdio>
#include <memory>

#include "explora/campaign.h"
#include "explora/planner.h"
#include "explora/store.h"

namespace {

class TurnInPlace : public explora::Planner {
 public:
  void plan(const explora::TeamView& view, explora::Comms&, std::vector<explora::RobotDirective>& directives,
            std::vector<explora::Event>& events) override {
    constexpr double kSpinTime = 20.0;  // s; a full turn or more at typical turn rates
    for (explora::RobotDirective& d : directives) {
      d.mode = explora::RobotDirective::Mode::kVelocity;
      d.velocity = {0.0, 0.5};
      d.behaviour = "spin";
    }
    if (view.time >= kSpinTime && !finished_) {
      for (explora::RobotDirective& d : directives) d.mode = explora::RobotDirective::Mode::kIdle;
      events.push_back({view.step, -1, "END", {{"reason", "spun"}}});
      finished_ = true;
    }
  }
  bool finished() const override { return finished_; }

 private:
  bool finished_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: custom_strategy DB\n");
    return 2;
  }
  explora::register_planner({"turn-in-place", "spin in place, then stop (an example from outside the library)",
                             [](const explora::TrialConfig&) { return std::make_unique<TurnInPlace>(); }});
  const explora::Campaign campaign = explora::parse_campaign(
      "name: example\nscenarios: [small]\nplanners: [turn-in-place, nearest-frontier]\nslam: [none]\n"
      "robots: [1]\nseeds: [1]\n",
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
