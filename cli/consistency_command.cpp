// explora consistency SCENARIO [trial options] [--runs N] [--duration S] [--noise-seed S]
//                     [--threads N] [--json] [--csv FILE]
// The Monte-Carlo consistency check of a SLAM back end (docs/slam.md): one true trajectory,
// `runs` runs of the back end on fresh noise, the run-averaged pose NEES against its band.
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "explora/consistency.h"
#include "explora/error.h"
#include "trial_options.h"

namespace explora::cli {
namespace {

struct ConsistencyCommandOptions {
  std::string scenario;
  TrialOptions trial;
  ConsistencyOptions mc;
  bool json = false;
  std::string csv;
};

int run(const ConsistencyCommandOptions& o) {
  const Scenario scenario = load_scenario(o.scenario);
  const TrialConfig config = o.trial.build(scenario);
  if (config.slam.backend == "none")
    throw InputError({"--slam", 0, 0}, "slam", "none", "the consistency check needs an estimator (ekf, pf)");
  const Trajectory trajectory = reference_trajectory(scenario, config, o.mc.duration_s);
  const ConsistencyResult r = run_consistency(scenario, config, trajectory, o.mc);
  if (!o.csv.empty()) {
    std::ofstream out(o.csv);
    if (!out) throw InputError({o.csv, 0, 0}, "cannot write file");
    out << "step,time_s,robot,mean_nees,band_lo,band_hi\n";
    for (int k = 0; k < r.steps; ++k)
      for (int i = 0; i < r.robots; ++i)
        out << fmt::format("{},{},{},{},{},{}\n", k + 1, (k + 1) * config.simulation.dt, i,
                           r.mean_nees[static_cast<std::size_t>(k) * r.robots + i], r.band_lo, r.band_hi);
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["scenario"] = scenario.name;
    j["slam"] = config.slam.backend;
    j["robots"] = r.robots;
    j["seed"] = config.seed;
    j["runs"] = r.runs;
    j["steps"] = r.steps;
    j["band"] = {r.band_lo, r.band_hi};
    j["fraction_in_band"] = r.fraction_in_band;
    j["fraction_above_band"] = r.fraction_above_band;
    j["fraction_below_band"] = r.fraction_below_band;
    j["nees_mean"] = r.nees_mean;
    j["single_run_in_bounds"] = r.single_run_in_bounds;
    j["normalised_error_mean"] = {r.normalised_error_mean.x(), r.normalised_error_mean.y(), r.normalised_error_mean.z()};
    j["normalised_error_rms"] = {r.normalised_error_rms.x(), r.normalised_error_rms.y(), r.normalised_error_rms.z()};
    j["landmark_nees_mean"] = r.landmark_nees_mean;
    j["run_nees_mean"] = r.run_nees_mean;
    j["wall_s"] = r.wall_s;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << fmt::format("{} robot(s) on {}, slam {}, {} runs of {} steps ({:.0f} s simulated)\n", r.robots,
                             scenario.name, config.slam.backend, r.runs, r.steps, r.steps * config.simulation.dt);
    std::cout << fmt::format("  run-averaged pose NEES in its 95 % band [{:.3f}, {:.3f}] on {:.1f} % of robot-steps "
                             "({:.1f} % above: overconfident, {:.1f} % below)\n",
                             r.band_lo, r.band_hi, 100.0 * r.fraction_in_band, 100.0 * r.fraction_above_band,
                             100.0 * r.fraction_below_band);
    std::cout << fmt::format("  mean pose NEES {:.3f} (3 when consistent); single runs in the chi2(3) bounds {:.1f} %\n",
                             r.nees_mean, 100.0 * r.single_run_in_bounds);
    std::cout << fmt::format("  error / sigma (x, y, theta): mean {:+.2f} {:+.2f} {:+.2f}, rms {:.2f} {:.2f} {:.2f}\n",
                             r.normalised_error_mean.x(), r.normalised_error_mean.y(), r.normalised_error_mean.z(),
                             r.normalised_error_rms.x(), r.normalised_error_rms.y(), r.normalised_error_rms.z());
    std::cout << fmt::format("  final landmark NEES mean {:.3f}; {:.1f} s wall\n", r.landmark_nees_mean, r.wall_s);
  }
  return 0;
}

}  // namespace

Action add_consistency_command(CLI::App& app) {
  auto o = std::make_shared<ConsistencyCommandOptions>();
  CLI::App* cmd = app.add_subcommand("consistency", "Monte-Carlo consistency of a SLAM back end on one trajectory");
  cmd->add_option("scenario", o->scenario, "scenario file, or the name of a bundled scenario")->required();
  o->trial.add_to(cmd);
  cmd->add_option("--runs", o->mc.runs, "Monte-Carlo runs")->capture_default_str()->check(CLI::Range(2, 100000));
  cmd->add_option("--duration", o->mc.duration_s, "s, simulated length of the trajectory")->capture_default_str();
  cmd->add_option("--noise-seed", o->mc.noise_seed, "run i draws the noise of seed noise-seed + i")->capture_default_str();
  cmd->add_option("--threads", o->mc.threads, "worker threads (0 = one per core)")->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_option("--csv", o->csv, "write the run-averaged NEES per step and robot to this CSV file");
  return [o] { return run(*o); };
}

}  // namespace explora::cli
