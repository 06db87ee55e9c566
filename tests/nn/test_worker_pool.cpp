// WorkerPool: every task of every step runs exactly once, on the step's own function, for any
// number of threads and under many short steps of changing size.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/worker_pool.hpp"

using hybridnav::nn::WorkerPool;

TEST(WorkerPool, RunsEveryTaskExactlyOnceOnAnyNumberOfThreads) {
  for (int threads : {1, 2, 3, 5}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int tasks : {0, 1, 2, 7, 64}) {
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(tasks));
      for (int round = 0; round < 20; ++round)
        pool.run(tasks, [&](int t) { hits[static_cast<std::size_t>(t)].fetch_add(1); });
      for (int t = 0; t < tasks; ++t) EXPECT_EQ(hits[t].load(), 20) << threads << " " << t;
    }
  }
  EXPECT_THROW(WorkerPool(0), hybridnav::core::InputError);
}

TEST(WorkerPool, RethrowsTheFirstErrorAfterTheStepAndStaysUsable) {
  WorkerPool pool(3);
  std::atomic<int> done{0};
  EXPECT_THROW(pool.run(8,
                        [&](int t) {
                          done.fetch_add(1);
                          if (t == 5) throw std::runtime_error("task 5");
                        }),
               std::runtime_error);
  EXPECT_EQ(done.load(), 8);  // the other tasks still ran
  std::atomic<int> again{0};
  pool.run(4, [&](int) { again.fetch_add(1); });
  EXPECT_EQ(again.load(), 4);
}

TEST(WorkerPool, ManyShortStepsOfChangingSizeRunEachTaskOnceOnItsOwnStep) {
  // Steps alternate between 2 and 4 tasks, as training alternates gradient chunks and
  // environment slots. A thread that comes late out of one step must not take a task of the
  // next one before that step is posted (it would run it with the next step's function, and
  // the task would then run a second time).
  WorkerPool pool(3);
  long duplicates = 0, missing = 0, foreign = 0;
  for (int step = 0; step < 200'000; ++step) {
    const int tasks = step % 2 == 0 ? 2 : 4;
    std::atomic<std::uint32_t> seen{0};
    std::atomic<int> runs{0};
    std::atomic<int> wrong_step{0};
    pool.run(tasks, [&, step](int t) {
      if (t >= tasks) wrong_step.fetch_add(1);
      const std::uint32_t bit = 1u << t;
      if (seen.fetch_or(bit) & bit) wrong_step.fetch_add(1);
      runs.fetch_add(1);
      (void)step;
    });
    duplicates += runs.load() > tasks;
    missing += runs.load() < tasks;
    foreign += wrong_step.load();
  }
  EXPECT_EQ(duplicates, 0);
  EXPECT_EQ(missing, 0);
  EXPECT_EQ(foreign, 0);
}
