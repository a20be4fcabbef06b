// explora scenario check FILE [--robots N]
// explora scenario import FILE.map -o FILE.yaml
#include <fmt/format.h>

#include <fstream>
#include <iostream>

#include "commands.h"
#include "explora/config.h"
#include "explora/error.h"
#include "explora/map_import.h"
#include "explora/memory_budget.h"
#include "explora/rng.h"
#include "explora/scenario.h"
#include "explora/world.h"

namespace explora::cli {

Action add_scenario_command(CLI::App& app) {
  struct Options {
    std::string file;
    int robots = 0;
    std::string map_file;
    std::string output;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("scenario", "work with scenario files");
  cmd->require_subcommand(1);
  CLI::App* check = cmd->add_subcommand("check", "validate a scenario file and print what it holds");
  check->add_option("file", o->file, "scenario file or bundled name")->required();
  check->add_option("--robots", o->robots, "also place this many robots (default: every fixed start)");
  CLI::App* import = cmd->add_subcommand("import", "convert the original tool's .map file to a scenario YAML file");
  import->add_option("file", o->map_file, ".map file")->required();
  import->add_option("-o,--output", o->output, "scenario file to write")->required();
  return [o, import] {
    if (import->parsed()) {
      const MapImport m = import_map_file(o->map_file);
      // check that the result is a valid scenario before writing it
      parse_scenario(m.yaml, o->output);
      for (const std::string& w : m.warnings) std::cerr << "warning: " << w << "\n";
      std::ofstream out(o->output, std::ios::binary);
      out << m.yaml;
      if (!out) throw InputError({o->output, 0, 0}, "cannot write file");
      std::cout << o->output << "\n";
      return 0;
    }
    const Scenario s = load_scenario(o->file);
    TrialConfig config;
    apply_scenario_defaults(config, s);
    validate_config(config);
    check_memory_budget(s, config, ResourceLimits{});  // before the World allocates its raster
    const World world(s, config.grid.resolution, config.grid.margin);
    const int robots = o->robots > 0 ? o->robots : std::max<int>(1, static_cast<int>(s.starts.size()));
    Rng rng = Rng::stream(config.seed, StreamKind::kPlacement, 0);
    const auto starts = choose_start_poses(s, world, robots, config.robot, config.camera, rng);
    long reachable = 0;
    for (auto v : world.footprint_reachable(starts, config.robot.passage_radius())) reachable += v;
    std::cout << fmt::format("{}: ok\n  name        {}\n  bounds      [{}, {}, {}, {}] m\n", s.source_path, s.name,
                             s.bounds.xmin, s.bounds.ymin, s.bounds.xmax, s.bounds.ymax);
    std::cout << fmt::format("  walls       {} segments, {} polygons ({} segments in all)\n", s.walls.size(),
                             s.polygons.size(), s.all_segments().size());
    std::cout << fmt::format("  landmarks   {}\n  starts      {} fixed{}\n", s.landmarks.size(), s.starts.size(),
                             s.placement ? ", grouped random placement" : "");
    std::cout << fmt::format("  reachable   {:.1f} m^2 of free space from {} start(s)\n",
                             reachable * config.grid.resolution * config.grid.resolution, robots);
    const MemoryEstimate memory = estimate_trial_memory(s, config);
    std::cout << fmt::format("  memory      about {:.0f} MiB a trial at the scenario defaults ({})\n", memory.total_bytes() / (1024.0 * 1024.0),
                             memory.describe(config.grid.resolution));
    return 0;
  };
}

}  // namespace explora::cli
