// A small fork-join pool for the work inside one step of a trial: the caller and threads() - 1
// workers run items [0, count) of one task (the robots' laser scans) and the call returns when all
// have run. Items must write only their own outputs (or a per-thread scratch, by the thread
// number the task is given), so that the result does not depend on the thread count.
//
// Between steps the first worker runs background jobs in the order they were posted (a trial's
// records on their way to the store): on a 2-core machine one spare core shares both, where a
// thread of each would contend with the critical path for it.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace explora {

class ForkJoinPool {
 public:
  /// threads counts the caller: 1 runs everything on the calling thread, starting no worker.
  explicit ForkJoinPool(int threads);
  /// Runs the background jobs still queued, then stops the workers.
  ~ForkJoinPool();
  ForkJoinPool(const ForkJoinPool&) = delete;
  ForkJoinPool& operator=(const ForkJoinPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  /// The threads the next runs' items use, clamped to [1, threads()] (all at first): a trial
  /// shares its cores with others that start and end around it. Background jobs still go to the
  /// first worker. Not while a run is in progress (the caller's thread only).
  void set_active_threads(int n);
  int active_threads() const { return active_; }
  /// Runs task(item, thread) for every item in [0, count); thread is in [0, threads()), 0 being
  /// the caller's. Rethrows the exception of the lowest item that threw, once all have run. Not
  /// reentrant: one caller at a time.
  void run(int count, const std::function<void(int item, int thread)>& task);
  /// Queues a job for the first worker, run after the jobs posted before it, between runs' items.
  /// It must not throw. Without workers (threads() == 1) it runs at once on the caller.
  void post(std::function<void()> job);

 private:
  void work(int thread);
  bool run_one_item(std::unique_lock<std::mutex>& lock, int thread);  // false when none is left

  std::vector<std::thread> workers_;
  int active_ = 1;  // set by the caller only, read by the workers under mutex_ during a run
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  // the current run, under mutex_
  const std::function<void(int, int)>* task_ = nullptr;
  int count_ = 0;
  int next_item_ = 0;      // the first item no thread has taken
  int items_done_ = 0;
  int failed_item_ = -1;
  std::exception_ptr failure_;
  std::deque<std::function<void()>> background_;
  bool stopping_ = false;
};

}  // namespace explora
