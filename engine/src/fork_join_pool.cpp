#include "fork_join_pool.h"

#include <algorithm>

namespace explora {

ForkJoinPool::ForkJoinPool(int threads) : active_(std::max(1, threads)) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

void ForkJoinPool::set_active_threads(int n) {
  std::lock_guard lock(mutex_);
  active_ = std::clamp(n, 1, threads());
}

ForkJoinPool::~ForkJoinPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

bool ForkJoinPool::run_one_item(std::unique_lock<std::mutex>& lock, int thread) {
  if (task_ == nullptr || next_item_ >= count_ || thread >= active_) return false;
  const int item = next_item_++;
  const std::function<void(int, int)>& task = *task_;
  lock.unlock();
  std::exception_ptr error;
  try {
    task(item, thread);
  } catch (...) {
    error = std::current_exception();
  }
  lock.lock();
  if (error && (failed_item_ < 0 || item < failed_item_)) {
    failed_item_ = item;
    failure_ = error;
  }
  if (++items_done_ == count_) finished_.notify_all();
  return true;
}

void ForkJoinPool::run(int count, const std::function<void(int, int)>& task) {
  if (count <= 0) return;
  if (active_ == 1 || count == 1) {
    for (int i = 0; i < count; ++i) task(i, 0);
    return;
  }
  std::unique_lock lock(mutex_);
  task_ = &task;
  count_ = count;
  next_item_ = 0;
  items_done_ = 0;
  failed_item_ = -1;
  failure_ = nullptr;
  wake_.notify_all();
  while (run_one_item(lock, 0)) {
  }
  // the items the workers took; a worker busy with a background job takes none, and is not waited for
  finished_.wait(lock, [this] { return items_done_ == count_; });
  task_ = nullptr;
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
}

void ForkJoinPool::post(std::function<void()> job) {
  if (workers_.empty()) {
    job();
    return;
  }
  {
    std::lock_guard lock(mutex_);
    background_.push_back(std::move(job));
  }
  wake_.notify_all();
}

void ForkJoinPool::work(int thread) {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (run_one_item(lock, thread)) continue;  // a run's items come first
    if (thread == 1 && !background_.empty()) {
      std::function<void()> job = std::move(background_.front());
      background_.pop_front();
      lock.unlock();
      job();
      lock.lock();
      continue;
    }
    if (stopping_) return;
    wake_.wait(lock);
  }
}

}  // namespace explora
