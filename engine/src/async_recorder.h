// A TrialRecorder that hands what a trial records to another recorder through a pool's background
// jobs, in the order the trial recorded it: the trial steps on while the store writes (a
// whole-floor trial spends about 4 % of its time in SQLite and in compressing grid snapshots).
// What reaches the store is the same; only when it is written differs. Used where a trial may use
// more than one thread (ResourceLimits::threads).
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>

#include "explora/trial.h"
#include "fork_join_pool.h"

namespace explora {

class AsyncRecorder final : public TrialRecorder {
 public:
  /// target and pool must outlive this object. At most max_queued records wait; the trial waits
  /// beyond that.
  AsyncRecorder(TrialRecorder& target, ForkJoinPool& pool, int max_queued = 256);
  /// Waits for what is queued to be written (errors dropped: a trial abandoned before its end
  /// leaves its records as a running trial, as without this recorder).
  ~AsyncRecorder() override;
  AsyncRecorder(const AsyncRecorder&) = delete;
  AsyncRecorder& operator=(const AsyncRecorder&) = delete;

  // Each rethrows the first error the target threw so far (a RecorderError, as its own call would
  // have, only some records later). begin and finish return once the target has done them.
  void begin(const TrialInfo& info) override;
  void record_step(const StepRecord& record) override;
  void record_grid(int step, const GridGeometry& geometry, const std::vector<std::uint8_t>& states) override;
  void record_landmarks(const std::vector<LandmarkEstimate>& landmarks) override;
  void finish(const TrialResult& result) override;

 private:
  void push(std::function<void(TrialRecorder&)> job);
  void wait_until_written();  // and rethrows the target's error, if any

  TrialRecorder& target_;
  ForkJoinPool& pool_;
  const int max_queued_;
  std::mutex mutex_;
  std::condition_variable written_;
  int queued_ = 0;  // posted, not yet done
  std::exception_ptr error_;
};

}  // namespace explora
