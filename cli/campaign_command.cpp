// explora campaign run FILE --db OUT [--jobs N] [--shard i/N]
// explora campaign plan FILE [--shard i/N]
// explora campaign slurm FILE --tasks N -o DIR [--cpus-per-task C] [--max-parallel K]
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.h"
#include "explora/campaign.h"
#include "explora/error.h"
#include "explora/store.h"
#include "explora/version.h"

namespace explora::cli {
namespace {

namespace fs = std::filesystem;

struct CampaignOptions {
  std::string file;
  std::string db;
  int jobs = 0;
  bool one_thread_per_trial = false;
  ResourceLimits limits;
  std::string shard;
  int tasks = 0;
  int cpus_per_task = 1;
  int max_parallel = 0;
  std::string out_dir;
};

// set by SIGINT/SIGTERM: no new trial starts; a second signal ends the process at once (the
// running trials stay 'running' and are replaced on the next run)
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set from a signal handler");

void on_stop_signal(int) {
  if (g_stop.exchange(true)) _exit(130);
  static const char kMessage[] =
      "\nexplora: stopping: no new trials start; running ones finish (signal again to abandon them)\n";
  const ssize_t ignored = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  (void)ignored;
}

// installs the handlers for the life of a run
class StopSignals {
 public:
  StopSignals() {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::string duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, (s / 60) % 60);
  if (s >= 60) return fmt::format("{}m{:02d}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

// a \r bar on a terminal; elsewhere (logs, Slurm output) a line every 10 % of the trials to run
class ProgressDisplay {
 public:
  explicit ProgressDisplay(bool terminal) : terminal_(terminal) {}

  void update(const CampaignProgress& p, bool last) {
    const int to_run = p.total - first_already_done(p);
    const int done = p.finished + p.failed + p.errors;
    std::string eta = "--";
    if (done > 0 && p.elapsed_s > 0) eta = duration(p.elapsed_s / done * std::max(0, to_run - done));
    const std::string counts =
        fmt::format("{}/{} done, {} failed{}, {} running, {} skipped (already recorded){}, {} elapsed, ETA {}", done,
                    to_run, p.failed, p.errors ? fmt::format(", {} errors", p.errors) : "", p.running,
                    p.already_done, p.elsewhere ? fmt::format(", {} left to another process", p.elsewhere) : "",
                    duration(p.elapsed_s), eta);
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = to_run > 0 ? kWidth * done / to_run : kWidth;
      std::fprintf(stderr, "\r[%s%s] %s\033[K%s", std::string(filled, '#').c_str(),
                   std::string(kWidth - filled, '.').c_str(), counts.c_str(), last ? "\n" : "");
      std::fflush(stderr);
      return;
    }
    const int decile = to_run > 0 ? 10 * done / to_run : 10;
    if (decile > last_decile_ || (last && done != last_done_)) {
      last_decile_ = decile;
      last_done_ = done;
      std::fprintf(stderr, "campaign: %s\n", counts.c_str());
      std::fflush(stderr);
    }
  }

 private:
  int first_already_done(const CampaignProgress& p) {
    if (already_done_ < 0) already_done_ = p.already_done;
    return already_done_;
  }
  bool terminal_;
  int already_done_ = -1;  // trials found while the run goes on count as skipped, not as to-do
  int last_decile_ = 0;
  int last_done_ = -1;
};

Shard choose_shard(const std::string& option) {
  if (!option.empty()) return parse_shard(option);
  if (auto s = shard_from_environment()) return *s;
  return {};
}

int run(const CampaignOptions& o) {
  const Campaign campaign = load_campaign(o.file);
  const Shard shard = choose_shard(o.shard);
  const std::vector<TrialSpec> specs = select_shard(expand_campaign(campaign), shard);

  g_stop = false;
  StopSignals signals;
  ProgressDisplay display(isatty(STDERR_FILENO) != 0);
  CampaignRunOptions run;
  run.db_path = o.db;
  run.jobs = o.jobs;
  run.share_idle_cores = !o.one_thread_per_trial;
  run.limits = o.limits;
  run.stop = &g_stop;
  run.on_progress = [&](const CampaignProgress& p) { display.update(p, false); };
  const CampaignRunResult result = run_campaign(specs, run);
  display.update(result.progress, true);
  for (const std::string& e : result.error_messages) std::fprintf(stderr, "error: %s\n", e.c_str());
  for (const auto& [version, count] : result.skipped_from_other_code)
    std::fprintf(stderr,
                 "warning: %d of the trials skipped as already recorded in %s were recorded by explora %s, not by "
                 "this build (%s); they were not rerun (use a new --db to rerun every trial with this build)\n",
                 count, o.db.c_str(), version.c_str(), explora::code_version().c_str());

  const CampaignProgress& p = result.progress;
  const int not_run = p.total - p.already_done - p.finished - p.failed - p.errors - p.elsewhere;
  std::cout << fmt::format("campaign {}: {} trials{}, {} already recorded, {} finished, {} failed, {} errors, {} not "
                           "run{} -> {}\n",
                           campaign.name, p.total,
                           shard.count > 1 ? fmt::format(" in shard {}/{}", shard.index, shard.count) : "",
                           p.already_done, p.finished, p.failed, p.errors, not_run,
                           p.elsewhere ? fmt::format(", {} being recorded by another process (run again once it ends)", p.elsewhere) : "",
                           o.db);
  if (result.complete()) return 0;
  return g_stop ? 130 : 1;
}

int plan(const CampaignOptions& o) {
  const Campaign campaign = load_campaign(o.file);
  const Shard shard = o.shard.empty() ? Shard{} : parse_shard(o.shard);
  const std::vector<TrialSpec> all = expand_campaign(campaign);
  const std::vector<TrialSpec> specs = select_shard(all, shard);
  std::cout << fmt::format("campaign {}: {} trials{}\n", campaign.name, specs.size(),
                           shard.count > 1 ? fmt::format(" of {} in shard {}/{}", all.size(), shard.index, shard.count) : "");
  std::cout << fmt::format("{:>5}  {:16}  {:12}  {:18}  {:6}  {:>6}  {:>6}  {}\n", "index", "trial_id", "scenario",
                           "planner", "slam", "robots", "seed", "sweep");
  for (const TrialSpec& s : specs) {
    std::string sweep;
    for (const std::string& a : s.overrides) sweep += (sweep.empty() ? "" : " ") + a;
    std::cout << fmt::format("{:>5}  {:16}  {:12}  {:18}  {:6}  {:>6}  {:>6}  {}\n", s.index, s.trial_id,
                             s.scenario->name, s.config.planner.name, s.config.slam.backend, s.config.robots,
                             s.config.seed, sweep);
  }
  return 0;
}

void write_file(const fs::path& path, const std::string& text, bool executable) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw InputError({path.string(), 0, 0}, "cannot write this file");
  if (executable) fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                                  fs::perm_options::add);
}

int slurm(const CampaignOptions& o) {
  const Campaign campaign = load_campaign(o.file);
  const std::size_t trials = expand_campaign(campaign).size();  // refuse a bad campaign now, not on the cluster
  const fs::path dir = fs::absolute(o.out_dir).lexically_normal();
  std::error_code ec;
  fs::create_directories(dir / "logs", ec);
  if (ec) throw InputError({dir.string(), 0, 0}, "-o", dir.string(), "cannot create this directory: " + ec.message());
  SlurmOptions s;
  s.explora_binary = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw std::runtime_error("cannot find the explora executable (/proc/self/exe): " + ec.message());
  s.campaign_file = fs::absolute(o.file).lexically_normal().string();
  s.out_dir = dir.string();
  s.job_name = campaign.name;
  s.tasks = o.tasks;
  s.cpus_per_task = o.cpus_per_task;
  s.max_parallel = o.max_parallel;
  const SlurmScripts scripts = make_slurm_scripts(s);
  write_file(dir / "array.sbatch", scripts.array_sbatch, false);
  write_file(dir / "merge.sbatch", scripts.merge_sbatch, false);
  write_file(dir / "submit.sh", scripts.submit_sh, true);
  std::cout << fmt::format("campaign {}: {} trials in {} array tasks{}\n", campaign.name, trials, o.tasks,
                           static_cast<std::size_t>(o.tasks) > trials ? " (some tasks have no trials)" : "");
  std::cout << fmt::format("wrote {0}/array.sbatch, {0}/merge.sbatch, {0}/submit.sh\n", dir.string());
  std::cout << fmt::format("submit with: {}/submit.sh  (results: {}/campaign.db)\n", dir.string(), dir.string());
  return 0;
}

}  // namespace

Action add_campaign_command(CLI::App& app) {
  auto o = std::make_shared<CampaignOptions>();
  CLI::App* cmd = app.add_subcommand("campaign", "run a campaign file: many trials, in parallel, resumably");
  cmd->require_subcommand(1);

  CLI::App* run_cmd = cmd->add_subcommand("run", "run the campaign's trials not yet recorded in --db");
  run_cmd->add_option("file", o->file, "campaign YAML (docs/campaigns.md)")->required();
  run_cmd->add_option("--db", o->db, "SQLite database to record into")->required();
  run_cmd->add_option("--jobs", o->jobs, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  run_cmd->add_flag("--one-thread-per-trial", o->one_thread_per_trial,
                    "each trial on one thread throughout (default: once fewer trials than jobs are left, "
                    "a trial of several robots takes the cores the others freed; the same bits either way)");
  run_cmd->add_option("--memory-budget", o->limits.memory_budget_mb,
                      "MiB each trial may use; a larger one is recorded as failed before it starts")
      ->capture_default_str();
  run_cmd->add_option("--shard", o->shard,
                      "run only slice i of N (0-based: spec index mod N == i); default from "
                      "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT");

  CLI::App* plan_cmd = cmd->add_subcommand("plan", "print the expanded trial list with trial ids");
  plan_cmd->add_option("file", o->file, "campaign YAML")->required();
  plan_cmd->add_option("--shard", o->shard, "only slice i of N");

  CLI::App* slurm_cmd = cmd->add_subcommand("slurm", "write a Slurm job array and a dependent merge job");
  slurm_cmd->add_option("file", o->file, "campaign YAML")->required();
  slurm_cmd->add_option("--tasks", o->tasks, "array tasks (shards)")->required()->check(CLI::Range(1, 100000));
  slurm_cmd->add_option("-o,--out", o->out_dir, "directory for the scripts, shard databases and results")->required();
  slurm_cmd->add_option("--cpus-per-task", o->cpus_per_task, "cores (worker threads) per task")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  slurm_cmd->add_option("--max-parallel", o->max_parallel, "at most this many tasks at once (0 = no limit)")
      ->check(CLI::Range(0, 100000));

  return [o, run_cmd, plan_cmd, slurm_cmd] {
    if (run_cmd->parsed()) return run(*o);
    if (plan_cmd->parsed()) return plan(*o);
    if (slurm_cmd->parsed()) return slurm(*o);
    return 2;
  };
}

}  // namespace explora::cli
