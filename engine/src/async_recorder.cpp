#include "async_recorder.h"

#include <algorithm>
#include <utility>

namespace explora {

AsyncRecorder::AsyncRecorder(TrialRecorder& target, ForkJoinPool& pool, int max_queued)
    : target_(target), pool_(pool), max_queued_(std::max(1, max_queued)) {}

AsyncRecorder::~AsyncRecorder() {
  std::unique_lock lock(mutex_);
  written_.wait(lock, [this] { return queued_ == 0; });
}

void AsyncRecorder::push(std::function<void(TrialRecorder&)> job) {
  {
    std::unique_lock lock(mutex_);
    written_.wait(lock, [this] { return queued_ < max_queued_ || error_; });
    if (error_) std::rethrow_exception(error_);
    ++queued_;
  }
  pool_.post([this, job = std::move(job)] {
    std::exception_ptr error;
    bool failed;
    {
      std::lock_guard lock(mutex_);
      failed = static_cast<bool>(error_);
    }
    if (!failed) {  // after an error nothing more is written: the target has said why it cannot
      try {
        job(target_);
      } catch (...) {
        error = std::current_exception();
      }
    }
    std::lock_guard lock(mutex_);
    if (error && !error_) error_ = error;
    --queued_;
    written_.notify_all();
  });
}

void AsyncRecorder::wait_until_written() {
  std::unique_lock lock(mutex_);
  written_.wait(lock, [this] { return queued_ == 0; });
  if (error_) std::rethrow_exception(error_);
}

void AsyncRecorder::begin(const TrialInfo& info) {
  push([info](TrialRecorder& t) { t.begin(info); });
  wait_until_written();
}

void AsyncRecorder::record_step(const StepRecord& record) {
  push([record](TrialRecorder& t) { t.record_step(record); });
}

void AsyncRecorder::record_grid(int step, const GridGeometry& geometry, const std::vector<std::uint8_t>& states) {
  push([step, geometry, states](TrialRecorder& t) { t.record_grid(step, geometry, states); });
}

void AsyncRecorder::record_landmarks(const std::vector<LandmarkEstimate>& landmarks) {
  push([landmarks](TrialRecorder& t) { t.record_landmarks(landmarks); });
}

void AsyncRecorder::finish(const TrialResult& result) {
  push([result](TrialRecorder& t) { t.finish(result); });
  wait_until_written();
}

}  // namespace explora
