// explora: run trials and campaigns, check scenarios, replay datasets, render and report.
#include <cstdio>
#include <utility>
#include <vector>

#include "commands.h"
#include "explora/error.h"
#include "explora/trial.h"
#include "explora/version.h"

int main(int argc, char** argv) {
  CLI::App app{"explora: multi-robot exploration and SLAM simulator"};
  app.set_version_flag("--version", "explora " + explora::code_version());
  app.require_subcommand(1);
  using namespace explora::cli;
  // each subcommand registers itself; the one the user chose runs after parsing
  const std::vector<std::pair<const char*, Action>> actions = {
      {"run", add_run_command(app)},         {"campaign", add_campaign_command(app)},
      {"scenario", add_scenario_command(app)}, {"list", add_list_command(app)},
      {"summary", add_summary_command(app)}, {"render", add_render_command(app)},
      {"report", add_report_command(app)},   {"db", add_db_command(app)},
      {"replay", add_replay_command(app)},   {"export", add_export_command(app)},
      {"consistency", add_consistency_command(app)}, {"coverage", add_coverage_command(app)},
      {"view", add_view_command(app)},
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& [name, action] : actions)
      if (app.got_subcommand(name)) return action();
  } catch (const explora::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const explora::RecorderError& e) {
    // the inputs were fine; the database could not take the trial (a full disk, say)
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 2;
}
