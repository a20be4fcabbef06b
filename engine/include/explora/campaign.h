// Campaigns: a YAML file of scenarios x strategies x SLAM back ends x team sizes x seeds (plus
// parameter sweeps) expands into trial specs with stable ids; a pool of worker threads runs the
// specs not yet recorded in a store, each trial committed whole; a shard runs a fixed slice into
// its own store, and Slurm scripts only choose the slice (docs/campaigns.md).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "explora/config.h"
#include "explora/error.h"
#include "explora/memory_budget.h"
#include "explora/metrics.h"
#include "explora/scenario.h"

namespace explora {

class Store;

/// A value read from the campaign file with where it sits there.
template <class T> struct Located {
  T value{};
  SourceLocation where;
};

/// One swept field: each value (YAML text) is applied with apply_config_override.
struct SweepAxis {
  Located<std::string> key;                  // dotted configuration path
  std::vector<Located<std::string>> values;  // in file order
};

/// A parsed campaign file. Empty planners / slam / robots / seeds mean "the base configuration's".
struct Campaign {
  std::string name;
  std::string source_path;                         // the campaign file ("<text>" when parsed from a string)
  std::vector<Located<std::string>> scenarios;     // resolved files, or bundled scenario names
  std::vector<Located<std::string>> planners;
  std::vector<Located<std::string>> slam;
  std::vector<Located<int>> robots;
  std::vector<Located<std::uint64_t>> seeds;
  std::optional<Located<std::string>> config;      // resolved path of the base trial configuration
  std::vector<SweepAxis> sweep;                    // cartesian product, first key outermost
};

/// Parses a campaign; relative scenario and config paths resolve against base_dir. Throws
/// InputError naming file, line, column, key, value and rule.
Campaign parse_campaign(const std::string& text, const std::string& path_for_errors, const std::string& base_dir);
/// Reads and parses a campaign file (paths relative to the file's directory).
Campaign load_campaign(const std::string& path);

/// One trial of a campaign, ready to run.
struct TrialSpec {
  int index = 0;          // position in the expansion; shards split on it
  std::string trial_id;   // make_trial_id: scenario content + full configuration (seed included)
  std::shared_ptr<const Scenario> scenario;
  TrialConfig config;
  std::vector<std::string> overrides;  // the sweep assignments of this trial, "key=value"
};

/// Trials a campaign expands into, counted without expanding it (a double: sweeps multiply).
double planned_trial_count(const Campaign& campaign);
/// The most trials one campaign may expand into; a larger one is refused before expanding.
inline constexpr double kMaxCampaignTrials = 100000;

/// Expands in a fixed order (scenario, planner, slam, robots, sweep, seed innermost). Each trial's
/// configuration is scenario defaults, then the config file, then the campaign's choices, then
/// the sweep, as `explora run` builds it, so both give the same trial id. Every configuration is
/// validated (errors point into the campaign file); two specs with one id are refused, and so is
/// a campaign of more than kMaxCampaignTrials trials.
std::vector<TrialSpec> expand_campaign(const Campaign& campaign);

/// A fixed slice of a campaign: the specs whose index mod count == index.
struct Shard {
  int index = 0;  // 0-based
  int count = 1;
};
/// Parses "i/N" with 0 <= i < N; `source` names the origin in errors ("--shard").
Shard parse_shard(const std::string& text, const std::string& source = "--shard");
/// The shard given by SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT, when both are set.
std::optional<Shard> shard_from_environment();
std::vector<TrialSpec> select_shard(const std::vector<TrialSpec>& specs, Shard shard);

/// Counts of a campaign run, reported while it runs.
struct CampaignProgress {
  int total = 0;         // specs given to the run
  int already_done = 0;  // completed in the store before the run began (skipped)
  int finished = 0;      // completed by this run, status finished
  int failed = 0;        // completed by this run, status failed
  int errors = 0;        // could not be recorded (store trouble); left for a rerun
  int elsewhere = 0;     // being recorded by another live process on the same file (left to it)
  int running = 0;
  double elapsed_s = 0;  // wall clock since the run began
  int remaining() const { return total - already_done - finished - failed - errors - elsewhere - running; }
};

struct CampaignRunOptions {
  std::string db_path;
  ResourceLimits limits;  // per trial; a trial over budget is recorded as failed, with the numbers
  int jobs = 0;  // worker threads; 0 = std::thread::hardware_concurrency()
  // the campaign's jobs are its cores: once fewer trials than jobs run (the last ones), a trial
  // takes the cores the others freed, up to one per robot and as far as its memory budget allows
  // (threads inside a trial give the same bits); false: one thread a trial throughout
  bool share_idle_cores = true;
  /// Once true (a signal handler may set it), no new trial starts; running trials finish.
  const std::atomic<bool>* stop = nullptr;
  /// No new trial starts once this many have started in this run; -1 = no limit (tests).
  int max_trials = -1;
  /// Called on the calling thread every progress_period and once at the end.
  std::function<void(const CampaignProgress&)> on_progress;
  std::chrono::milliseconds progress_period{250};
};

struct CampaignRunResult {
  CampaignProgress progress;               // at the end
  std::vector<std::string> error_messages;  // one per error, "TRIAL_ID: what"
  /// Skipped trials recorded by another build (trials.code_version), counted per code version:
  /// they stand as recorded, so a resumed campaign may mix results of two builds.
  std::map<std::string, int> skipped_from_other_code;
  bool complete() const { return progress.already_done + progress.finished + progress.failed == progress.total; }
};

/// Runs the specs not yet completed in the store at db_path on a pool of worker threads, each
/// with its own Store connection and whole trials. A trial that fails (or cannot even be set up)
/// is recorded as failed with its reason; the others go on. Throws InputError when the store
/// cannot be opened.
CampaignRunResult run_campaign(const std::vector<TrialSpec>& specs, const CampaignRunOptions& options);

/// The limits of one trial of a campaign whose jobs are `cores` cores: threads for as many of them
/// as help it (one per robot: its scans are the parallel part) and its memory budget allows, of
/// which it uses its share, max(1, cores / trials_running), asked between steps. One core, a
/// single robot or a budget that fits one thread only: base unchanged. trials_running must
/// outlive the trial.
ResourceLimits shared_core_limits(const TrialSpec& spec, const ResourceLimits& base, int cores,
                                  const std::atomic<int>& trials_running);

/// Runs one spec and records it; a Trial that cannot be constructed (a planner factory that
/// throws, a placement that fails, a trial over the memory budget) is recorded as failed with the
/// reason.
TrialResult record_trial_spec(const TrialSpec& spec, Store& store, const ResourceLimits& limits = {});

/// The scripts of `explora campaign slurm`: an sbatch job array whose task i runs shard i/N into
/// DIR/shard-i.db, a merge job (after the array, afterok) that merges them into DIR/campaign.db
/// and writes the report when the build has a report command, and submit.sh submitting both.
struct SlurmScripts {
  std::string array_sbatch;
  std::string merge_sbatch;
  std::string submit_sh;
};
struct SlurmOptions {
  std::string explora_binary;   // absolute path of the explora command the jobs run
  std::string campaign_file;    // absolute
  std::string out_dir;          // absolute
  std::string job_name;         // the campaign's name
  int tasks = 1;                // array tasks (shards)
  int cpus_per_task = 1;        // each task's worker threads
  int max_parallel = 0;         // array throttle (%K); 0 = none
};
SlurmScripts make_slurm_scripts(const SlurmOptions& options);

}  // namespace explora
