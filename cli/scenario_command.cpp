// explora scenario check FILE [--robots N]
#include <fmt/format.h>

#include <iostream>

#include "commands.h"
#include "explora/config.h"
#include "explora/rng.h"
#include "explora/scenario.h"
#include "explora/world.h"

namespace explora::cli {

Action add_scenario_command(CLI::App& app) {
  struct Options {
    std::string file;
    int robots = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("scenario", "work with scenario files");
  cmd->require_subcommand(1);
  CLI::App* check = cmd->add_subcommand("check", "validate a scenario file and print what it holds");
  check->add_option("file", o->file, "scenario file or bundled name")->required();
  check->add_option("--robots", o->robots, "also place this many robots (default: every fixed start)");
  return [o] {
    const Scenario s = load_scenario(o->file);
    TrialConfig config;
    apply_scenario_defaults(config, s);
    validate_config(config);
    const World world(s, config.grid.resolution, config.grid.margin);
    const int robots = o->robots > 0 ? o->robots : std::max<int>(1, static_cast<int>(s.starts.size()));
    Rng rng = Rng::stream(config.seed, StreamKind::kPlacement, 0);
    const auto starts = choose_start_poses(s, world, robots, config.robot, config.camera, rng);
    long reachable = 0;
    for (auto v : world.reachable_free(starts)) reachable += v;
    std::cout << fmt::format("{}: ok\n  name        {}\n  bounds      [{}, {}, {}, {}] m\n", s.source_path, s.name,
                             s.bounds.xmin, s.bounds.ymin, s.bounds.xmax, s.bounds.ymax);
    std::cout << fmt::format("  walls       {} segments, {} polygons ({} segments in all)\n", s.walls.size(),
                             s.polygons.size(), s.all_segments().size());
    std::cout << fmt::format("  landmarks   {}\n  starts      {} fixed{}\n", s.landmarks.size(), s.starts.size(),
                             s.placement ? ", grouped random placement" : "");
    std::cout << fmt::format("  reachable   {:.1f} m^2 of free space from {} start(s)\n",
                             reachable * config.grid.resolution * config.grid.resolution, robots);
    return 0;
  };
}

}  // namespace explora::cli
