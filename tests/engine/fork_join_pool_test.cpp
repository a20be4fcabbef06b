// The pool that runs a step's per-robot work and the records' background jobs.
#include "fork_join_pool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace explora {
namespace {

TEST(ForkJoinPool, RunsEveryItemOnceOnAThreadItNames) {
  for (int threads : {1, 2, 3}) {
    ForkJoinPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int count : {0, 1, 2, 7, 100}) {
      std::vector<int> runs(static_cast<std::size_t>(count), 0), on(static_cast<std::size_t>(count), -1);
      pool.run(count, [&](int item, int thread) {
        ++runs[static_cast<std::size_t>(item)];
        on[static_cast<std::size_t>(item)] = thread;
      });
      for (int i = 0; i < count; ++i) {
        EXPECT_EQ(runs[static_cast<std::size_t>(i)], 1) << threads << " threads, item " << i << " of " << count;
        EXPECT_GE(on[static_cast<std::size_t>(i)], 0);
        EXPECT_LT(on[static_cast<std::size_t>(i)], threads);
      }
    }
  }
}

TEST(ForkJoinPool, ItemsRunOnSeveralThreadsAtOnce) {
  // two items that each wait for the other to have started: done only if both run at once
  ForkJoinPool pool(2);
  std::atomic<int> started{0};
  pool.run(2, [&](int, int) {
    ++started;
    while (started.load() < 2) {
    }
  });
  EXPECT_EQ(started.load(), 2);
}

TEST(ForkJoinPool, ActiveThreadsBoundTheThreadsThatRunItems) {
  ForkJoinPool pool(3);
  EXPECT_EQ(pool.active_threads(), 3);
  for (int active : {1, 2, 3, 0, 9}) {
    pool.set_active_threads(active);
    const int expected = std::clamp(active, 1, 3);
    EXPECT_EQ(pool.active_threads(), expected);
    for (int round = 0; round < 20; ++round) {
      std::vector<int> on(64, -1);
      pool.run(64, [&](int item, int thread) { on[static_cast<std::size_t>(item)] = thread; });
      for (int t : on) {
        EXPECT_GE(t, 0);
        EXPECT_LT(t, expected) << "with " << active << " active";
      }
    }
  }
  // two items that wait for each other still run at once with two of three active
  pool.set_active_threads(2);
  std::atomic<int> started{0};
  pool.run(2, [&](int, int) {
    ++started;
    while (started.load() < 2) {
    }
  });
  EXPECT_EQ(started.load(), 2);
}

TEST(ForkJoinPool, RethrowsTheLowestFailedItemAfterAllHaveRun) {
  ForkJoinPool pool(2);
  std::atomic<int> ran{0};
  try {
    pool.run(50, [&](int item, int) {
      ++ran;
      if (item == 7 || item == 31) throw std::runtime_error("item " + std::to_string(item));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 7");
  }
  EXPECT_EQ(ran.load(), 50);
  // and the pool is fine afterwards
  std::atomic<int> again{0};
  pool.run(10, [&](int, int) { ++again; });
  EXPECT_EQ(again.load(), 10);
}

TEST(ForkJoinPool, BackgroundJobsRunInTheOrderPostedBesideRuns) {
  for (int threads : {1, 2}) {
    std::vector<int> order;
    {
      ForkJoinPool pool(threads);
      for (int j = 0; j < 200; ++j) {
        pool.post([&order, j] { order.push_back(j); });  // one consumer: no lock needed
        if (j % 10 == 0) pool.run(4, [](int, int) {});
      }
    }  // the destructor runs what is still queued
    ASSERT_EQ(order.size(), 200u) << threads << " threads";
    for (int j = 0; j < 200; ++j) EXPECT_EQ(order[static_cast<std::size_t>(j)], j);
  }
}

}  // namespace
}  // namespace explora
