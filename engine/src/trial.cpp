// The step loop. Order within a step (docs/architecture): true motion with the previous step's
// commands, sensors, SLAM, grid at the estimated poses, planner, controller, metrics, record.
#include "explora/trial.h"

#include <algorithm>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>

#include "explora/error.h"
#include "explora/frontier.h"
#include "explora/laser.h"
#include "explora/motion_guard.h"
#include "explora/rng.h"
#include "explora/stereo_camera.h"
#include "explora/version.h"
#include "anchored_submaps.h"
#include "contact_release.h"
#include "planners/planning_radii.h"
#include "planning_grid.h"
#include "association_metrics.h"
#include "async_recorder.h"
#include "bumper.h"
#include "fork_join_pool.h"
#include "slam/covariance_check.h"
#include "slam/data_association.h"
#include "track_retreat.h"

namespace explora {

std::string make_trial_id(const Scenario& scenario, const TrialConfig& config) {
  std::string key = scenario.content_hash + "\n" + config_to_json(config).dump();
  // only a strategy defined at run time has a source hash: built-in trials keep their ids
  if (const std::string source = planner_source_hash(config.planner.name); !source.empty()) key += "\nsource " + source;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(key.data(), key.size())));
  return buf;
}

namespace {

bool finite_pose(const Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

// where a sensor mounted at (ox, oy) in the robot frame sits in the world
Pose2 mounted(const Pose2& robot, double ox, double oy) {
  const Eigen::Vector2d p = robot.transform({ox, oy});
  return {p.x(), p.y(), robot.theta};
}

}  // namespace

struct Trial::State {
  const Scenario* scenario;
  TrialConfig config;
  TrialInfo info;
  World world;
  std::vector<Eigen::Vector2d> footprint;
  OccupancyGrid grid;
  std::optional<AnchoredSubmaps> submaps;  // grid.anchoring "landmarks": the grid follows the landmarks' estimate
  // with submaps and grid.control_grid "plain": every scan also drawn where it was taken, for the
  // controller, the footprint guard and avoid-obstacles
  std::optional<OccupancyGrid> plain_grid;
  // with the plain grid and grid.control_obstacles kept or recent: the anchored grid with what that
  // grid's hits show occupied, for the planner (planning_grid.h)
  std::optional<PlanningGrid> planning_grid;
  // developer diagnostic (docs/slam.md): with EXPLORA_SHADOW_ANCHORING set, a second grid of
  // anchored submaps built from the same scans and estimates, so that both grids are measured on
  // one trajectory; said on stderr at the end, never recorded
  std::optional<OccupancyGrid> shadow_grid;
  std::optional<AnchoredSubmaps> shadow_submaps;
  std::unique_ptr<SlamBackend> slam;
  std::unique_ptr<Planner> planner;
  Comms comms;

  std::vector<Pose2> true_poses;
  std::vector<Rng> odometry_rng, laser_rng, camera_rng, descriptor_rng;
  std::vector<Descriptor> descriptors;  // by scenario landmark index
  bool map_full_reported = false;
  std::vector<RobotDirective> directives;
  std::vector<ControlOutput> control;
  std::vector<bool> collided;
  double carrot_clearance = 0.0;  // m, the path follower's (robot.passage_radius())
  std::vector<std::optional<Eigen::Vector2d>> contact;  // per robot: this step's bumper contact, robot frame
  std::vector<Bumper> bumpers;
  std::vector<TrackRetreat> retreats;  // per robot: its track, for backing out of a wedge
  // grid.release_contacts: the contacts last handed back to the laser, and the step it was done
  std::vector<int> released_contacts;
  int contacts_released_at = -1;
  bool plan_again_without_disputed_contacts(std::vector<Event>& events);
  // the robots' scans of a step: simulated and traced on the pool, applied to the grid in robot
  // order (so the grid is the same whatever the thread count)
  ForkJoinPool pool;  // ResourceLimits::thread_count() threads
  std::function<int()> thread_share;  // ResourceLimits::thread_share
  std::vector<ScanTracer> tracers;                // per thread
  std::vector<LaserScan> scans;                   // per robot
  std::vector<std::vector<ScanCell>> scan_cells;  // per robot
  SlamStepInput slam_input;
  StepRecord record;

  // explored-fraction bookkeeping, incremental over the grid's changed cells
  std::vector<std::uint8_t> reachable;
  std::vector<std::uint8_t> counted;
  long reachable_cells = 0;
  int step_cap = 0;  // simulation.step_cap of the reachable area
  long explored_cells = 0;

  // stuck detector: where each robot was when its current window began
  std::vector<Pose2> anchor_pose;
  std::vector<double> anchor_time;

  std::vector<double> ate_sum_sq;
  std::vector<long> ate_samples;
  // consistency: pose NEES per robot-step against the two-sided 95% chi2(3) bounds
  double nees_lo = 0, nees_hi = 0, nees_sum = 0, nis_sum = 0;
  long nees_samples = 0, nees_in_bounds = 0, nis_dof_sum = 0;
  std::vector<std::uint8_t> landmark_seen;  // by true landmark id
  std::vector<int> landmark_index;          // true id -> index into the scenario's landmarks
  int step = 0;
  double time = 0.0;
  bool done = false;
  TrialResult result;

  State(const Scenario& s, const TrialConfig& c, int threads)
      : scenario(&s),
        config(c),
        world(s, c.grid.resolution, c.grid.margin),
        footprint(c.robot.footprint_points()),
        grid(world.geometry(), c.grid),
        slam(make_slam_backend(c)),
        planner(make_planner(c)),
        comms(c.comms, c.robots, Rng::stream(c.seed, StreamKind::kComms, 0)),
        pool(threads),
        tracers(static_cast<std::size_t>(pool.threads())),
        scans(static_cast<std::size_t>(c.robots)),
        scan_cells(static_cast<std::size_t>(c.robots)) {
    // with the true pose nothing moves, a back end that does not say what each robot observed
    // anchors nothing, and counts do not move: all keep the plain grid
    if (c.grid.anchors_submaps() && slam->reports_observed_landmarks()) {
      submaps.emplace(grid, c.robots);
      if (c.grid.control_grid == "plain") plain_grid.emplace(world.geometry(), c.grid.control_grid_config());
      if (c.grid.plans_with_control_obstacles())
        planning_grid.emplace(grid, c.grid.control_obstacles == "recent" ? c.grid.control_obstacle_time
                                                                          : std::numeric_limits<double>::infinity());
    }
    if (std::getenv("EXPLORA_SHADOW_ANCHORING") && c.grid.model == "log-odds") {
      shadow_grid.emplace(world.geometry(), c.grid);
      shadow_submaps.emplace(*shadow_grid, c.robots);
    }
  }
};

Trial::Trial(const Scenario& scenario, const TrialConfig& config, const ResourceLimits& limits) {
  validate_config(config);
  check_memory_budget(scenario, config, limits);
  state_ = std::make_unique<State>(scenario, config, limits.thread_count());
  State& s = *state_;
  s.thread_share = limits.thread_share;
  const int n = config.robots;

  Rng placement = Rng::stream(config.seed, StreamKind::kPlacement, 0);
  s.true_poses = choose_start_poses(scenario, s.world, n, config.robot, config.camera, placement);
  for (int r = 0; r < n; ++r) {
    s.odometry_rng.push_back(Rng::stream(config.seed, StreamKind::kOdometry, r));
    s.laser_rng.push_back(Rng::stream(config.seed, StreamKind::kLaser, r));
    s.camera_rng.push_back(Rng::stream(config.seed, StreamKind::kCamera, r));
    s.descriptor_rng.push_back(Rng::stream(config.seed, StreamKind::kDescriptorNoise, r));
  }
  s.descriptors = landmark_descriptors(scenario.landmarks, config.appearance, config.seed);
  s.directives.assign(n, RobotDirective{});
  s.control.assign(n, ControlOutput{});
  s.collided.assign(n, false);
  s.contact.assign(n, std::nullopt);
  s.carrot_clearance = config.robot.passage_radius();
  s.bumpers.assign(n, Bumper(config.controller.bump_backoff_time, config.controller.bump_backoff_speed,
                              config.robot.w_max, config.simulation.dt));
  s.retreats.assign(n, TrackRetreat(config.controller, config.simulation.dt, config.robot.v_max, config.robot.w_max));
  s.anchor_pose = s.true_poses;
  s.anchor_time.assign(n, 0.0);
  s.ate_sum_sq.assign(n, 0.0);
  s.ate_samples.assign(n, 0);
  s.result.metrics.path_length_m.assign(n, 0.0);

  s.info.trial_id = make_trial_id(scenario, config);
  s.info.scenario_name = scenario.name;
  s.info.scenario_hash = scenario.content_hash;
  s.info.scenario_content = scenario.content;
  s.info.planner = config.planner.name;
  s.info.slam = config.slam.backend;
  s.info.robots = n;
  s.info.seed = config.seed;
  s.info.config_json = config_to_json(config).dump();
  s.info.code_version = code_version();
  s.info.start_poses = s.true_poses;

  s.reachable = s.world.footprint_reachable(s.true_poses, config.robot.passage_radius());
  s.counted.assign(s.reachable.size(), 0);
  for (auto v : s.reachable) s.reachable_cells += v;
  const double cell_area = s.world.geometry().resolution * s.world.geometry().resolution;
  s.step_cap = config.simulation.step_cap(static_cast<double>(s.reachable_cells) * cell_area);

  // the start poses are known: they fix the global frame of every estimator
  s.slam->initialize(s.true_poses);
  s.nees_lo = chi2_quantile(0.025, 3);
  s.nees_hi = chi2_quantile(0.975, 3);
  int max_id = -1;
  for (const Landmark& l : scenario.landmarks) max_id = std::max(max_id, l.id);
  s.landmark_seen.assign(static_cast<std::size_t>(max_id + 1), 0);
  s.slam_input.odometry.assign(n, OdometryIncrement{});
  s.slam_input.observations.assign(n, {});
}

Trial::~Trial() = default;

const TrialInfo& Trial::info() const { return state_->info; }
bool Trial::finished() const { return state_->done; }
const TrialResult& Trial::result() const { return state_->result; }
const World& Trial::world() const { return state_->world; }
const OccupancyGrid& Trial::grid() const { return state_->grid; }
const TeamEstimate& Trial::estimate() const { return state_->slam->estimate(); }
const std::vector<Pose2>& Trial::true_poses() const { return state_->true_poses; }
int Trial::steps_done() const { return state_->step; }

// Where the team would end `done`: bumper contacts that the laser beneath them reads free may be
// what hides the frontiers left (a contact drawn at a drifted pose narrows a door the laser sees
// open, and seals a room). Those that cut the robots off from free space the laser has seen, with
// a frontier in it and large against what they reach (contact_release.h), go back to the laser
// and the planner plans again. If it ends at once, nothing lay behind them: they are marked again,
// so that the final grid is the one the team ended with. The anchored grid (grid.anchoring) keeps
// no laser evidence beneath a mark.
bool Trial::State::plan_again_without_disputed_contacts(std::vector<Event>& events) {
  State& s = *this;
  const GridConfig& g = s.config.grid;
  if (!g.bumper_contacts || !g.release_contacts || s.submaps) return false;
  if (s.contacts_released_at == s.step - 1) {
    s.grid.restore_contacts(s.released_contacts);
    events.push_back(make_event(s.step, -1, "CONTACTS_RESTORED", {{"cells", s.released_contacts.size()}}));
    s.released_contacts.clear();
    s.contacts_released_at = -1;
    return false;
  }
  std::vector<int> disputed = s.grid.contacts_read_free();
  if (disputed.empty()) return false;
  disputed = contacts_hiding_frontiers(s.grid, disputed, s.slam->estimate().poses, planning_clearance(s.config),
                                       s.config.planner.path_cost, g.release_min_share);
  if (disputed.empty() || !s.planner->resume(s.step)) return false;
  s.grid.release_contacts(disputed);
  nlohmann::json at = nlohmann::json::array();
  for (const int cell : disputed) {
    const Eigen::Vector2d centre = s.grid.geometry().cell_center(cell);
    at.push_back({centre.x(), centre.y()});
  }
  events.push_back(make_event(s.step, -1, "CONTACTS_RELEASED", {{"cells", std::move(at)}}));
  s.released_contacts = std::move(disputed);
  s.contacts_released_at = s.step;
  return true;
}

bool Trial::step(TrialRecorder* recorder) {
  State& s = *state_;
  if (s.done) return false;
  const TrialConfig& c = s.config;
  const int n = c.robots;
  const double dt = c.simulation.dt;
  ++s.step;
  s.time = s.step * dt;
  StepRecord& rec = s.record;
  rec.events.clear();
  rec.robots.resize(n);

  // 1. true motion with the commands of the previous step, as far as the walls allow
  for (int r = 0; r < n; ++r) {
    const Pose2 before = s.true_poses[r];
    const VelocityCommand cmd = s.control[r].command;
    bool blocked = false;
    const Pose2 after = s.bumpers[r].move(s.world, s.footprint, before, cmd, blocked);
    s.collided[r] = blocked;
    s.contact[r].reset();
    if (blocked && c.grid.bumper_contacts)
      if (const auto touch = s.world.contact_point(unicycle_step(before, cmd.v, cmd.w, dt), s.footprint))
        s.contact[r] = after.inverse_transform(*touch);
    s.result.metrics.collisions += blocked;
    s.true_poses[r] = after;
    s.result.metrics.path_length_m[r] += std::hypot(after.x - before.x, after.y - before.y);
    // 2. odometry of that motion
    s.slam_input.odometry[r] = sample_odometry(odometry_increment(before, after, c.odometry.reverse == "negative"), c.odometry, s.odometry_rng[r]);
    simulate_stereo(s.world, after, c.camera, s.camera_rng[r], s.slam_input.observations[r],
                    {&s.descriptors, c.appearance.noise, &s.descriptor_rng[r]});
  }

  // 3. SLAM
  s.slam_input.step = s.step;
  s.slam_input.oracle_poses = &s.true_poses;
  s.slam->step(s.slam_input);
  const TeamEstimate& est = s.slam->estimate();
  for (int r = 0; r < n; ++r) {
    if (!finite_pose(est.poses[r]))
      throw TrialFailure(s.step, "estimated pose of robot " + std::to_string(r) + " is not finite");
    // whatever the back end (a registered one included), what it exports must be a covariance
    if (const std::string problem = covariance_problem(est.pose_covariances[r]); !problem.empty())
      throw TrialFailure(s.step, s.slam->name() + ": pose covariance of robot " + std::to_string(r) + " " + problem);
  }

  // 4. laser scans from the true poses, integrated at the estimated poses: each robot's scan
  // and its cells with its own noise stream on any thread, then the cells applied in robot order
  s.pool.run(n, [&](int r, int thread) {
    LaserScan& scan = s.scans[static_cast<std::size_t>(r)];
    simulate_laser(s.world, s.true_poses[r], c.laser, s.laser_rng[r], scan);
    scan.sensor_pose = mounted(est.poses[r], c.laser.offset_x, c.laser.offset_y);
    s.tracers[static_cast<std::size_t>(thread)].trace(s.grid, scan, c.laser, s.scan_cells[static_cast<std::size_t>(r)]);
  });
  if (s.submaps) s.submaps->update(est, s.grid);
  if (s.shadow_submaps) {
    s.shadow_submaps->update(est, *s.shadow_grid);
    for (int r = 0; r < n; ++r) s.shadow_submaps->add_scan(r, s.scan_cells[static_cast<std::size_t>(r)], *s.shadow_grid);
  }
  for (int r = 0; r < n; ++r) {
    int hits = 0;
    for (bool h : s.scans[static_cast<std::size_t>(r)].hit) hits += h;
    rec.robots[r].laser_hits = hits;
    if (s.submaps) s.submaps->add_scan(r, s.scan_cells[static_cast<std::size_t>(r)], s.grid);
    else s.grid.apply(s.scan_cells[static_cast<std::size_t>(r)]);
    if (s.plain_grid) s.plain_grid->apply(s.scan_cells[static_cast<std::size_t>(r)]);
  }
  // bumper contacts, placed by the estimated pose like the scans; just past the touched surface,
  // so that the cell is the wall's and not the free one in front of it
  for (int r = 0; r < n; ++r) {
    if (!s.contact[r]) continue;
    const Eigen::Vector2d local = *s.contact[r];
    const double reach = local.norm();
    const Eigen::Vector2d inside = reach > 0.0 ? Eigen::Vector2d(local * (1.0 + 0.01 / reach)) : local;
    const Eigen::Vector2d at = est.poses[r].transform(inside);
    const int cell = s.grid.geometry().index_at(at.x(), at.y());
    if (cell >= 0 && s.plain_grid) s.plain_grid->mark_contact(cell);
    if (cell >= 0 && s.grid.mark_contact(cell)) {
      const Eigen::Vector2d centre = s.grid.geometry().cell_center(cell);
      rec.events.push_back(make_event(s.step, r, "CONTACT", {{"cell", {centre.x(), centre.y()}}}));
    }
  }
  if (s.plain_grid) {
    const std::vector<int> control_changed = s.plain_grid->take_changed();
    if (s.planning_grid) s.planning_grid->update(s.grid, *s.plain_grid, s.scan_cells, control_changed, s.time);
  }
  // explored: reachable cells known now (a moved submap can leave a cell unknown again)
  for (int cell : s.grid.take_changed()) {
    if (!s.reachable[cell]) continue;
    const bool known = s.grid.state(cell) != CellState::kUnknown;
    if (known && !s.counted[cell]) {
      s.counted[cell] = 1;
      ++s.explored_cells;
    } else if (!known && s.counted[cell]) {
      s.counted[cell] = 0;
      --s.explored_cells;
    }
  }

  // 5. planner
  s.comms.deliver(s.true_poses);
  TeamView view;
  view.step = s.step;
  view.time = s.time;
  view.config = &c;
  view.grid = s.planning_grid ? &s.planning_grid->grid() : &s.grid;
  view.control_grid = s.plain_grid ? &*s.plain_grid : nullptr;
  view.estimate = &est;
  view.last_control = &s.control;
  const ParallelRun parallel = [&s](int count, const std::function<void(int, int)>& task) { s.pool.run(count, task); };
  view.parallel = &parallel;
  view.threads = s.pool.threads();
  s.planner->plan(view, s.comms, s.directives, rec.events);
  for (const Message& m : s.comms.take_sent())
    rec.events.push_back(make_event(s.step, m.from, "MESSAGE",
                          {{"type", m.type}, {"to", m.to}, {"values", m.values}}));

  // 6. controller, steering by the estimated pose
  const OccupancyGrid& control_grid = view.local_grid();
  for (int r = 0; r < n; ++r) {
    const RobotDirective& d = s.directives[r];
    ControlOutput out;
    // a wedged robot backs out along its track, arc by arc: the walls allowed each arc, so
    // neither the guard's look at the grid nor the bumper's straight reverse may change one
    TrackRetreat& retreat = s.retreats[r];
    retreat.observe(est.poses[r], s.collided[r]);
    if (d.mode != RobotDirective::Mode::kIdle && retreat.wedged()) {
      if (const double distance = retreat.start(control_grid, s.footprint); distance > 0.0) {
        ++s.result.metrics.retreats;
        rec.events.push_back(make_event(s.step, r, "RETREAT",
                                        {{"at", {est.poses[r].x, est.poses[r].y}}, {"distance_m", distance}}));
      }
    }
    if (retreat.active()) {
      out.carrot = est.poses[r].position();
      out.command = retreat.command();
      s.bumpers[r].cancel_backoff();
      s.control[r] = out;
      continue;
    }
    if (d.mode == RobotDirective::Mode::kFollowPath)
      out = follow_path(control_grid, est.poses[r], d.path, c.controller, c.robot.v_max, c.robot.w_max, s.carrot_clearance);
    else if (d.mode == RobotDirective::Mode::kVelocity)
      out.command = d.velocity;
    // right after a blocked motion the bumper has the robot (its back-off and escapes): a guard
    // that turned a blocked command into a turn the walls block too would repeat it for ever
    if (d.mode != RobotDirective::Mode::kIdle && !s.collided[r]) {
      const Eigen::Vector2d* target = d.mode == RobotDirective::Mode::kFollowPath ? &out.carrot : d.has_goal ? &d.goal : nullptr;
      const GuardedCommand guarded = guard_command(control_grid, est.poses[r], s.footprint, out.command, target, c.controller,
                                                   c.robot.v_max, c.robot.w_max, dt);
      s.result.metrics.guarded_commands += guarded.action != GuardAction::kPassed && guarded.action != GuardAction::kNoSafeMotion;
      out.command = guarded.command;
    }
    out.command = s.bumpers[r].command(out.command);
    s.control[r] = out;
  }

  // 7. metrics and the record of this step
  const double explored =
      s.reachable_cells ? static_cast<double>(s.explored_cells) / static_cast<double>(s.reachable_cells) : 0.0;
  rec.team.step = s.step;
  rec.team.time = s.time;
  rec.team.explored_fraction = explored;
  rec.team.known_cells = s.grid.known_cells();
  rec.team.landmarks_mapped = static_cast<int>(est.landmarks.size());
  rec.team.slam = s.slam->last_step_stats();
  {
    const SlamStepStats& st = rec.team.slam;
    add_association(s.result.metrics, st);
    // a full map silently loses every landmark seen after it: said once, as it happens
    if (st.capacity_rejected > 0 && !s.map_full_reported) {
      s.map_full_reported = true;
      rec.events.push_back(make_event(s.step, -1, "MAP_FULL",
                            {{"landmarks", static_cast<int>(est.landmarks.size())}, {"rejected", st.capacity_rejected}}));
    }
  }
  rec.team.frontier_cells = -1;  // counted only on grid-snapshot steps (a full-grid pass)
  rec.team.nees = 0;
  rec.team.nees_dof = 0;
  if (rec.team.slam.nis_dof > 0) {
    s.nis_sum += rec.team.slam.nis;
    s.nis_dof_sum += rec.team.slam.nis_dof;
  }
  bool all_stuck = true;
  // a wait for a retry whose time the planner has set is no sign of a stuck team: the window
  // starts again after it (otherwise a reopened passage's 240 s back-off ended teams `stuck`)
  const bool awaiting_retry = s.planner->awaits_retry(s.time);
  for (int r = 0; r < n; ++r) {
    RobotStepRecord& rr = rec.robots[r];
    rr.true_pose = s.true_poses[r];
    rr.estimated_pose = est.poses[r];
    rr.pose_covariance = est.pose_covariances[r];
    rr.command = s.control[r].command;
    rr.has_goal = s.directives[r].has_goal;
    rr.goal = s.directives[r].goal;
    rr.observations = static_cast<int>(s.slam_input.observations[r].size());
    rr.collided = s.collided[r];
    rr.behaviour = s.directives[r].behaviour;
    const double ex = est.poses[r].x - s.true_poses[r].x, ey = est.poses[r].y - s.true_poses[r].y;
    s.ate_sum_sq[r] += ex * ex + ey * ey;
    ++s.ate_samples[r];
    for (const StereoObservation& o : s.slam_input.observations[r])
      if (o.landmark_id >= 0 && o.landmark_id < static_cast<int>(s.landmark_seen.size())) s.landmark_seen[o.landmark_id] = 1;
    // a zero covariance (ground truth, or the known start) has no NEES
    const Eigen::Matrix3d& P = est.pose_covariances[r];
    if (P.determinant() > 1e-18) {
      const Eigen::Vector3d e(ex, ey, wrap_angle(est.poses[r].theta - s.true_poses[r].theta));
      const double nees = e.dot(P.ldlt().solve(e));
      if (!std::isfinite(nees)) throw TrialFailure(s.step, "pose NEES of robot " + std::to_string(r) + " is not finite");
      rec.team.nees += nees;
      rec.team.nees_dof += 3;
      s.nees_sum += nees;
      ++s.nees_samples;
      s.nees_in_bounds += nees >= s.nees_lo && nees <= s.nees_hi;
    }
    const Pose2& a = s.anchor_pose[r];
    if (std::hypot(s.true_poses[r].x - a.x, s.true_poses[r].y - a.y) > c.simulation.stuck_distance) {
      s.anchor_pose[r] = s.true_poses[r];
      s.anchor_time[r] = s.time;
    } else if (awaiting_retry) {
      s.anchor_time[r] = s.time;
    }
    all_stuck = all_stuck && s.time - s.anchor_time[r] >= c.simulation.stuck_time;
  }

  // 8. termination
  std::string termination, reason;
  if (s.planner->finished()) {
    reason = s.planner->stuck_reason();
    termination = reason.empty() ? "done" : "stuck";
    if (reason.empty()) reason = "no reachable frontier left";
    if (termination == "done" && s.plan_again_without_disputed_contacts(rec.events)) termination.clear();
  } else if (all_stuck) {
    termination = "stuck";
    reason = "no robot moved " + Validator::str(c.simulation.stuck_distance) + " m in " +
             Validator::str(c.simulation.stuck_time) + " s";
  } else if (s.step >= s.step_cap) {
    termination = "step_cap";
    reason = "step cap of " + std::to_string(s.step_cap) + " reached";
  }
  const bool last = !termination.empty();
  if (last || (c.recording.grid_every > 0 && s.step % c.recording.grid_every == 0)) {
    rec.team.frontier_cells = static_cast<int>(find_frontier_cells(s.grid).size());
    if (recorder) recorder->record_grid(s.step, s.grid.geometry(), s.grid.states());
  }
  if (recorder) recorder->record_step(rec);

  if (last) {
    TrialMetrics& m = s.result.metrics;
    s.done = true;
    s.result.status = "finished";
    s.result.termination = termination;
    s.result.reason = reason;
    m.steps = s.step;
    m.exploration_time_s = s.time;
    m.explored_fraction = explored;
    m.occupancy_accuracy = occupancy_accuracy(s.world.occupied(), s.grid);
    m.path_length_total_m = 0;
    for (double l : m.path_length_m) m.path_length_total_m += l;
    m.landmarks_mapped = static_cast<int>(est.landmarks.size());
    for (auto seen : s.landmark_seen) m.landmarks_seen += seen;
    if (c.slam.backend != "none") {
      double sum = 0;
      long count = 0;
      for (int r = 0; r < n; ++r) {
        sum += s.ate_sum_sq[r];
        count += s.ate_samples[r];
        m.ate_rms_per_robot_m.push_back(s.ate_samples[r] ? std::sqrt(s.ate_sum_sq[r] / s.ate_samples[r]) : kNoValue);
        m.final_pose_error_m.push_back(std::hypot(est.poses[r].x - s.true_poses[r].x, est.poses[r].y - s.true_poses[r].y));
      }
      m.ate_rms_m = count ? std::sqrt(sum / static_cast<double>(count)) : kNoValue;
      m.set_map_error(landmark_map_error(est.landmarks, s.scenario->landmarks));
      if (s.nees_samples) {
        m.nees_mean = s.nees_sum / static_cast<double>(s.nees_samples);
        m.nees_in_bounds_fraction = static_cast<double>(s.nees_in_bounds) / static_cast<double>(s.nees_samples);
      }
      if (s.nis_dof_sum) m.nis_mean = s.nis_sum / static_cast<double>(s.nis_dof_sum);
      finish_association(m);
    }
    if (recorder && c.recording.landmarks && !est.landmarks.empty()) recorder->record_landmarks(est.landmarks);
    if (recorder) recorder->finish(s.result);
    if (s.shadow_grid) {
      long known = 0;
      for (std::size_t i = 0; i < s.reachable.size(); ++i)
        known += s.reachable[i] && s.shadow_grid->state(static_cast<int>(i)) != CellState::kUnknown;
      std::fprintf(stderr,
                   "shadow anchoring: grid explored %.4f occupancy accuracy %.4f; anchored explored %.4f occupancy "
                   "accuracy %.4f (%d submaps, %ld redraws, %.1f MiB)\n",
                   explored, m.occupancy_accuracy, static_cast<double>(known) / static_cast<double>(s.reachable_cells),
                   occupancy_accuracy(s.world.occupied(), *s.shadow_grid), s.shadow_submaps->submaps(),
                   s.shadow_submaps->redraws(), static_cast<double>(s.shadow_submaps->memory_bytes()) / (1024.0 * 1024.0));
    }
  }
  return !s.done;
}

TrialResult Trial::run(TrialRecorder* recorder, const std::atomic<bool>* stop) {
  State& s = *state_;
  // with a thread to spare, the store writes while the trial steps on
  std::optional<AsyncRecorder> async;
  if (recorder && s.pool.threads() > 1) recorder = &async.emplace(*recorder, s.pool);
  if (recorder) recorder->begin(s.info);
  try {
    for (;;) {
      if (stop && stop->load(std::memory_order_relaxed)) break;
      if (s.thread_share) s.pool.set_active_threads(s.thread_share());
      if (!step(recorder)) break;
    }
  } catch (const RecorderError&) {
    throw;  // nothing more can be recorded; the recorder has said why
  } catch (const TrialFailure& e) {
    s.done = true;
    s.result.status = "failed";
    s.result.termination = "error";
    s.result.reason = e.what();
    s.result.metrics.steps = s.step;
    if (recorder) recorder->finish(s.result);
  } catch (const std::exception& e) {
    s.done = true;
    s.result.status = "failed";
    s.result.termination = "error";
    s.result.reason = std::string("step ") + std::to_string(s.step) + ": " + e.what();
    s.result.metrics.steps = s.step;
    if (recorder) recorder->finish(s.result);
  }
  return s.result;
}

TrialResult run_trial(const Scenario& scenario, const TrialConfig& config, TrialRecorder* recorder,
                      const ResourceLimits& limits) {
  Trial trial(scenario, config, limits);
  return trial.run(recorder);
}

}  // namespace explora
