// The `explora` command's subcommands. Each adds itself to the CLI11 app and runs when chosen.
// Exit codes: 0 success, 1 a trial failed, 2 bad input.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace explora {
struct StoredTrial;
}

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
Action add_consistency_command(CLI::App& app);
Action add_coverage_command(CLI::App& app);
Action add_view_command(CLI::App& app);

/// Warns on stderr when `stored` (read back from `db` instead of being run again) was recorded
/// by another build than this one.
void warn_if_recorded_by_another_build(const explora::StoredTrial& stored, const std::string& db);
void warn_if_recorded_by_another_build(const std::string& trial_id, const std::string& recorded_by, const std::string& db);

}  // namespace explora::cli
