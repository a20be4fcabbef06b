// The campaign worker pool: whole trials on worker threads, each with its own Store connection
// on one file (WAL, busy timeout), skipping trials already completed there.
#include <algorithm>
#include <atomic>
#include <cassert>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "explora/campaign.h"
#include "explora/memory_budget.h"
#include "explora/store.h"
#include "explora/trial.h"
#include "explora/version.h"

namespace explora {

TrialResult record_trial_spec(const TrialSpec& spec, Store& store, const ResourceLimits& limits) {
  std::unique_ptr<Trial> trial;
  std::string setup_error;
  try {
    trial = std::make_unique<Trial>(*spec.scenario, spec.config, limits);
  } catch (const std::exception& e) {
    setup_error = e.what();
  }
  auto recorder = store.make_recorder();
  if (trial) {
    assert(trial->info().trial_id == spec.trial_id);
    return trial->run(recorder.get());
  }
  // no Trial to ask: the inputs alone identify the failed trial
  TrialInfo info;
  info.trial_id = spec.trial_id;
  info.scenario_name = spec.scenario->name;
  info.scenario_hash = spec.scenario->content_hash;
  info.scenario_content = spec.scenario->content;
  info.planner = spec.config.planner.name;
  info.slam = spec.config.slam.backend;
  info.robots = spec.config.robots;
  info.seed = spec.config.seed;
  info.config_json = config_to_json(spec.config).dump();
  info.code_version = code_version();
  recorder->begin(info);
  TrialResult result;
  result.status = "failed";
  result.termination = "error";
  result.reason = "setup: " + setup_error;
  recorder->finish(result);
  return result;
}

namespace {

// lowers the count of running trials however the trial ends
struct RunningTrial {
  std::atomic<int>& count;
  ~RunningTrial() { --count; }
};

}  // namespace

ResourceLimits shared_core_limits(const TrialSpec& spec, const ResourceLimits& base, int cores,
                                  const std::atomic<int>& trials_running) {
  ResourceLimits limits = base;
  int threads = std::min(cores, std::max(1, spec.config.robots));
  try {
    const double budget = base.memory_budget_mb * 1024.0 * 1024.0;
    while (threads > 1 && estimate_trial_memory(*spec.scenario, spec.config, threads).total_bytes() > budget) --threads;
  } catch (const std::exception&) {
    threads = 1;  // the trial's own checks will say what is wrong
  }
  if (threads <= 1) return limits;
  limits.threads = threads;
  limits.thread_share = [cores, &trials_running] { return std::max(1, cores / std::max(1, trials_running.load())); };
  return limits;
}

CampaignRunResult run_campaign(const std::vector<TrialSpec>& specs, const CampaignRunOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  CampaignRunResult out;
  CampaignProgress& p = out.progress;
  p.total = static_cast<int>(specs.size());

  std::vector<const TrialSpec*> todo;
  {
    // creates the store (schema) once, before the workers race to open it
    auto store = Store::open(options.db_path, OpenMode::kReadWrite);
    const std::string this_code = code_version();
    for (const TrialSpec& s : specs) {
      if (!store->has_completed_trial(s.trial_id)) {
        todo.push_back(&s);
        continue;
      }
      ++p.already_done;
      if (const auto recorded = store->trial(s.trial_id); recorded && recorded->code_version != this_code)
        ++out.skipped_from_other_code[recorded->code_version];
    }
  }

  int jobs = options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency());
  const int cores = std::max(1, jobs);  // before the clamp: a campaign of one trial still has them
  jobs = std::clamp(jobs, 1, std::max(1, static_cast<int>(todo.size())));
  std::atomic<int> trials_running{0};

  std::mutex mutex;
  std::condition_variable changed;
  std::size_t next = 0;
  int started_trials = 0;
  int workers_left = todo.empty() ? 0 : jobs;

  auto take = [&]() -> const TrialSpec* {
    std::lock_guard lock(mutex);
    if (next >= todo.size()) return nullptr;
    if (options.stop && options.stop->load()) return nullptr;
    if (options.max_trials >= 0 && started_trials >= options.max_trials) return nullptr;
    ++started_trials;
    ++p.running;
    return todo[next++];
  };
  auto error = [&](const std::string& message) {
    std::lock_guard lock(mutex);
    out.error_messages.push_back(message);
  };

  auto worker = [&] {
    std::unique_ptr<Store> store;
    try {
      store = Store::open(options.db_path, OpenMode::kReadWrite);
    } catch (const std::exception& e) {
      error(std::string("opening the store: ") + e.what());
    }
    while (store) {
      const TrialSpec* spec = take();
      if (!spec) break;
      std::string status;
      std::string problem;
      try {
        // another process on the same file may have recorded it since the run began
        if (store->has_completed_trial(spec->trial_id)) {
          status = "already";
        } else {
          const ResourceLimits limits = options.share_idle_cores
                                            ? shared_core_limits(*spec, options.limits, cores, trials_running)
                                            : options.limits;
          ++trials_running;
          const RunningTrial counted{trials_running};
          status = record_trial_spec(*spec, *store, limits).status;
        }
      } catch (const TrialBusyError&) {
        status = "elsewhere";  // another campaign on the same file runs it now
      } catch (const std::exception& e) {
        problem = spec->trial_id + ": " + e.what();
      }
      {
        std::lock_guard lock(mutex);
        --p.running;
        if (!problem.empty()) {
          ++p.errors;
          out.error_messages.push_back(problem);
        } else if (status == "already") {
          ++p.already_done;
        } else if (status == "elsewhere") {
          ++p.elsewhere;
        } else if (status == "finished") {
          ++p.finished;
        } else {
          ++p.failed;
        }
      }
      changed.notify_all();
    }
    std::lock_guard lock(mutex);
    --workers_left;
    changed.notify_all();
  };

  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
  std::vector<std::thread> threads;
  // the count is read before any worker starts: a worker that finds nothing to do lowers
  // workers_left at once, and a loop reading it would start too few and wait for ever
  const int workers = workers_left;
  for (int i = 0; i < workers; ++i) threads.emplace_back(worker);
  {
    std::unique_lock lock(mutex);
    while (workers_left > 0) {
      changed.wait_for(lock, options.progress_period, [&] { return workers_left == 0; });
      if (workers_left > 0 && options.on_progress) {
        p.elapsed_s = elapsed();
        const CampaignProgress snapshot = p;
        lock.unlock();
        options.on_progress(snapshot);
        lock.lock();
      }
    }
  }
  for (auto& t : threads) t.join();
  p.elapsed_s = elapsed();
  if (options.on_progress) options.on_progress(p);
  return out;
}

}  // namespace explora
