// The exploration-strategy seam. One Planner object drives the whole team; it sees the team's
// estimate and map (never the truth), talks through Comms and tells each robot what to do.
// Strategies register by name, so one written outside the library works like a built-in one.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "explora/comms.h"
#include "explora/controller.h"
#include "explora/cost_map.h"
#include "explora/occupancy_grid.h"
#include "explora/planner_config.h"
#include "explora/slam.h"
#include "explora/validator.h"

namespace explora {

struct TrialConfig;

/// One decision worth recording (plans with their scores, mode changes, messages, END).
struct Event {
  int step = 0;
  int robot = -1;  // -1 = the team
  std::string type;
  std::string data_json = "{}";  // a JSON object, as stored (make_event writes it)
};

/// An event whose data is `data` (a JSON object) as text. Kept out of line so that the headers
/// most code includes need no JSON.
Event make_event(int step, int robot, std::string type, const nlohmann::json& data);

/// What a planner tells one robot for this step.
struct RobotDirective {
  enum class Mode { kIdle, kFollowPath, kVelocity };
  Mode mode = Mode::kIdle;
  std::vector<int> path;                            // kFollowPath: cells from the robot to the goal
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();   // world point of the current target
  bool has_goal = false;
  VelocityCommand velocity;                         // kVelocity: direct command (reactive strategies)
  std::string behaviour;                            // short label recorded per step ("explore", ...)
};

/// Runs task(item, thread) for every item in [0, count), at once where the trial has threads for
/// it (ResourceLimits::threads; thread numbers a per-thread scratch). Items must not touch each
/// other's data, so that the result does not depend on the thread count.
using ParallelRun = std::function<void(int count, const std::function<void(int item, int thread)>& task)>;

/// What a planner sees each step.
struct TeamView {
  int step = 0;
  double time = 0.0;  // s of simulated time
  const TrialConfig* config = nullptr;
  const OccupancyGrid* grid = nullptr;
  // the grid local obstacle avoidance reads (GridConfig::control_grid); null: `grid`
  const OccupancyGrid* control_grid = nullptr;
  const TeamEstimate* estimate = nullptr;
  const std::vector<ControlOutput>* last_control = nullptr;  // per robot, from the previous step
  const ParallelRun* parallel = nullptr;                     // null: one after another
  int threads = 1;                                           // parallel's thread numbers are below this

  /// What a behaviour that keeps the robot off walls reads (avoid-obstacles, the carrot in sight).
  const OccupancyGrid& local_grid() const { return control_grid != nullptr ? *control_grid : *grid; }

  /// Runs task for items [0, count) through `parallel`, or in order where there is none.
  void run_parallel(int count, const std::function<void(int item, int thread)>& task) const {
    if (parallel != nullptr) (*parallel)(count, task);
    else
      for (int i = 0; i < count; ++i) task(i, 0);
  }
};

class Planner {
 public:
  virtual ~Planner() = default;
  /// Updates `directives` (one per robot, kept between steps) and appends decisions to `events`.
  virtual void plan(const TeamView& view, Comms& comms, std::vector<RobotDirective>& directives,
                    std::vector<Event>& events) = 0;
  /// True once the team's exploration has ended (an END was issued).
  virtual bool finished() const = 0;
  /// Once finished(): why the team ended with a frontier it could still reach (a robot shut in
  /// by passages the team closed; the trial ends `stuck` with this reason), or empty for `done`.
  virtual std::string stuck_reason() const { return {}; }
  /// Whether a robot stands waiting, at `time` (s), for a retry the planner has set a time for (a
  /// goal given up, a passage closed after stalls): the trial's stuck detector
  /// (simulation.stuck_time) does not count such waits. Each place and goal has a bounded number of
  /// tries (planner.no_progress_tries), so a team cannot wait so for ever.
  virtual bool awaits_retry(double /*time*/) const { return false; }
  /// Once finished() with no stuck reason, the trial may have changed the team's map under the
  /// planner (it released bumper contacts that the laser reads free, grid.release_contacts) and
  /// ask it to go on: every robot plans again at the next step, END messages sent up to `step`
  /// are void, and finished() is false until a new END. Returns whether the planner went on; one
  /// that cannot (the default) stays finished.
  virtual bool resume(int /*step*/) { return false; }
};

using PlannerFactory = std::function<std::unique_ptr<Planner>(const TrialConfig& config)>;

struct PlannerRegistration {
  std::string name;
  std::string description;
  PlannerFactory factory;
  /// Empty for strategies compiled into the program. A strategy defined at run time (in Python)
  /// gives a digest of its source: it joins the trial id (make_trial_id), so that an edited
  /// strategy's trials are not read back as the old one's.
  std::string source_hash = {};
  /// The strategy's own settings with their defaults, visited as planner.<settings_key>.*
  /// (SettingsOf<MarketConfig>, say); none when null. PlannerConfig gets them from here.
  std::string settings_key = {};
  std::shared_ptr<const SettingsSection> settings = {};
};

/// Registers a strategy by name; a later registration under the same name replaces it. Throws
/// std::invalid_argument for settings without a settings_key, or with one that a field of
/// PlannerConfig or another strategy's settings already use.
void register_planner(PlannerRegistration registration);
/// Registered strategies, sorted by name.
std::vector<PlannerRegistration> planners();
/// The source_hash of the strategy registered under `name`; empty when it has none or no strategy
/// has that name.
std::string planner_source_hash(const std::string& name);
/// Builds the strategy named by config.planner.name; throws InputError for an unknown name.
std::unique_ptr<Planner> make_planner(const TrialConfig& config);

}  // namespace explora
