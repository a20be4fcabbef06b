// The `explora` command's subcommands. Each adds itself to the CLI11 app and runs when chosen.
// Exit codes: 0 success, 1 a trial failed, 2 bad input.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace explora::cli {

/// A subcommand's action, run after parsing.
using Action = std::function<int()>;

Action add_run_command(CLI::App& app);
Action add_scenario_command(CLI::App& app);
Action add_list_command(CLI::App& app);
Action add_summary_command(CLI::App& app);
Action add_render_command(CLI::App& app);
Action add_report_command(CLI::App& app);
Action add_campaign_command(CLI::App& app);
Action add_db_command(CLI::App& app);
Action add_replay_command(CLI::App& app);
Action add_export_command(CLI::App& app);

}  // namespace explora::cli
