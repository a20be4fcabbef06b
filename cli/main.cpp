// explora: run trials, check scenarios, list what is available, summarise a database.
#include <cstdio>

#include "commands.h"
#include "explora/error.h"

int main(int argc, char** argv) {
  CLI::App app{"explora: multi-robot exploration and SLAM simulator"};
  app.require_subcommand(1);
  explora::cli::Action run = explora::cli::add_run_command(app);
  explora::cli::Action scenario = explora::cli::add_scenario_command(app);
  explora::cli::Action list = explora::cli::add_list_command(app);
  explora::cli::Action summary = explora::cli::add_summary_command(app);
  explora::cli::Action render = explora::cli::add_render_command(app);
  explora::cli::Action replay = explora::cli::add_replay_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (app.got_subcommand("run")) return run();
    if (app.got_subcommand("scenario")) return scenario();
    if (app.got_subcommand("list")) return list();
    if (app.got_subcommand("summary")) return summary();
    if (app.got_subcommand("render")) return render();
    if (app.got_subcommand("replay")) return replay();
  } catch (const explora::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 2;
}
