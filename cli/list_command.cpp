// explora list [--fields]
#include <fmt/format.h>

#include <iostream>

#include "commands.h"
#include "explora/config.h"
#include "explora/planner.h"
#include "explora/scenario.h"
#include "explora/slam.h"

namespace explora::cli {

Action add_list_command(CLI::App& app) {
  auto fields = std::make_shared<bool>(false);
  auto markdown = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("list", "list strategies, SLAM back ends, bundled scenarios and configuration fields");
  cmd->add_flag("--fields", *fields, "also list every configuration field with its default, unit and meaning");
  cmd->add_flag("--markdown", *markdown, "print only the configuration fields, as a Markdown table (docs/config.md)");
  return [fields, markdown] {
    if (*markdown) {
      std::cout << "| field | type | default | unit | meaning |\n| --- | --- | --- | --- | --- |\n";
      for (const auto& f : describe_config(TrialConfig{}))
        std::cout << fmt::format("| `{}` | {} | `{}` | {} | {} |\n", f.path, f.type, f.value, f.unit, f.doc);
      return 0;
    }
    std::cout << "planners:\n";
    for (const auto& p : planners()) std::cout << fmt::format("  {:<18} {}\n", p.name, p.description);
    std::cout << "slam back ends:\n";
    for (const auto& s : slam_backends()) std::cout << fmt::format("  {:<18} {}\n", s.name, s.description);
    std::cout << "bundled scenarios (" << bundled_scenario_dir() << "):\n";
    for (const auto& n : bundled_scenario_names()) std::cout << "  " << n << "\n";
    if (*fields) {
      std::cout << "configuration fields (--set key=value):\n";
      for (const auto& f : describe_config(TrialConfig{}))
        std::cout << fmt::format("  {:<36} {:<7} {:<22} {:<8} {}\n", f.path, f.type, f.value, f.unit, f.doc);
    }
    return 0;
  };
}

}  // namespace explora::cli
