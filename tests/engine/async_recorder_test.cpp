// Records written through the pool's background jobs: all of them, in order, errors passed on.
#include "async_recorder.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace explora {
namespace {

// writes down what it is asked to record; fails from the call numbered fail_at on
class ListRecorder : public TrialRecorder {
 public:
  explicit ListRecorder(int fail_at = -1) : fail_at_(fail_at) {}
  void begin(const TrialInfo& info) override { add("begin " + info.trial_id); }
  void record_step(const StepRecord& r) override { add("step " + std::to_string(r.team.step)); }
  void record_grid(int step, const GridGeometry&, const std::vector<std::uint8_t>& states) override {
    add("grid " + std::to_string(step) + " " + std::to_string(states.size()));
  }
  void record_landmarks(const std::vector<LandmarkEstimate>& l) override { add("landmarks " + std::to_string(l.size())); }
  void finish(const TrialResult& r) override { add("finish " + r.status); }
  std::vector<std::string> calls;

 private:
  void add(std::string call) {
    if (fail_at_ >= 0 && static_cast<int>(calls.size()) >= fail_at_) throw RecorderError("disk full at " + call);
    calls.push_back(std::move(call));
  }
  int fail_at_;
};

void record_a_trial(TrialRecorder& r, int steps) {
  TrialInfo info;
  info.trial_id = "t";
  r.begin(info);
  for (int s = 1; s <= steps; ++s) {
    StepRecord rec;
    rec.team.step = s;
    if (s % 50 == 0) {
      std::vector<std::uint8_t> states(static_cast<std::size_t>(s), 1);
      r.record_grid(s, GridGeometry{}, states);
    }  // the states vector is gone before the grid is written: the recorder keeps a copy
    r.record_step(rec);
  }
  r.record_landmarks(std::vector<LandmarkEstimate>(3));
  TrialResult result;
  result.status = "finished";
  r.finish(result);
}

TEST(AsyncRecorder, WritesWhatADirectRecorderWouldInTheSameOrder) {
  ListRecorder direct;
  record_a_trial(direct, 500);
  for (int threads : {1, 2}) {
    ForkJoinPool pool(threads);
    ListRecorder target;
    {
      AsyncRecorder async(target, pool, 8);  // a short queue: the producer waits for the writer
      record_a_trial(async, 500);
      // finish returned: everything is written
      EXPECT_EQ(target.calls.size(), direct.calls.size());
    }
    EXPECT_EQ(target.calls, direct.calls) << threads << " threads";
  }
}

TEST(AsyncRecorder, PassesTheTargetsErrorOnAndWritesNothingAfterIt) {
  ForkJoinPool pool(2);
  ListRecorder target(100);  // fails at its 101st call
  bool thrown = false;
  try {
    AsyncRecorder async(target, pool, 8);
    record_a_trial(async, 500);
  } catch (const RecorderError& e) {
    thrown = true;
    EXPECT_NE(std::string(e.what()).find("disk full at step"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(thrown);
  EXPECT_EQ(target.calls.size(), 100u);
  EXPECT_EQ(target.calls.back(), "step 98");  // begin, steps 1-49, grid 50, step 50, 51-98
}

}  // namespace
}  // namespace explora
