// WorkerPool: one parallel step at a time, tasks claimed from a shared counter.
#include "hybridnav/nn/worker_pool.hpp"

#include <chrono>
#include <string>
#include <utility>

#include "hybridnav/core/error.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define HYBRIDNAV_PAUSE() _mm_pause()
#else
#define HYBRIDNAV_PAUSE() std::this_thread::yield()
#endif

namespace hybridnav::nn {
namespace {

/// How long an idle thread polls for the next step before it sleeps.
constexpr std::chrono::microseconds kSpin{200};

}  // namespace

WorkerPool::WorkerPool(int threads) {
  if (threads < 1)
    throw core::InputError("worker threads must be >= 1, got " + std::to_string(threads));
  for (int t = 1; t < threads; ++t) threads_.emplace_back([this] { workerLoop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

namespace {

constexpr std::uint64_t kFieldMask = (std::uint64_t{1} << 20) - 1;
constexpr std::uint64_t kStepMask = (std::uint64_t{1} << 24) - 1;

std::uint64_t stepOf(std::uint64_t state) {
  return state >> 40;
}

}  // namespace

bool WorkerPool::claim(std::uint64_t step, int& task, int& tasks) {
  std::uint64_t v = state_.load(std::memory_order_acquire);
  for (;;) {
    if (stepOf(v) != step) return false;
    const std::uint64_t total = (v >> 20) & kFieldMask, next = v & kFieldMask;
    if (next >= total) return false;
    if (state_.compare_exchange_weak(v, v + 1, std::memory_order_acq_rel,
                                     std::memory_order_acquire)) {
      task = static_cast<int>(next);
      tasks = static_cast<int>(total);
      return true;
    }
  }
}

void WorkerPool::drain(std::uint64_t step) {
  int task = 0, tasks = 0;
  while (claim(step, task, tasks)) {
    try {
      (*fn_)(task);
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    if (finished_.fetch_add(1, std::memory_order_acq_rel) + 1 == tasks) {
      std::lock_guard lock(mutex_);
      done_.notify_all();
    }
  }
}

void WorkerPool::workerLoop() {
  std::uint64_t seen = 0;
  for (;;) {
    // Poll for a new step, then sleep until one is posted.
    const auto until = std::chrono::steady_clock::now() + kSpin;
    while (generation_.load(std::memory_order_acquire) == seen &&
           std::chrono::steady_clock::now() < until)
      HYBRIDNAV_PAUSE();
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
      seen = generation_.load(std::memory_order_acquire);
      if (stop_) return;
    }
    drain(stepOf(state_.load(std::memory_order_acquire)));
  }
}

void WorkerPool::run(int tasks, const std::function<void(int)>& fn) {
  if (tasks <= 0) return;
  if (threads_.empty() || tasks == 1) {
    for (int t = 0; t < tasks; ++t) fn(t);
    return;
  }
  if (tasks > kMaxTasks)
    throw core::InputError("worker pool: " + std::to_string(tasks) + " tasks in one step, more " +
                           "than the limit of " + std::to_string(kMaxTasks));
  const std::uint64_t step = ++steps_ & kStepMask;
  {
    std::lock_guard lock(mutex_);
    fn_ = &fn;
    finished_.store(0, std::memory_order_relaxed);
    error_ = nullptr;
    // Publishes fn_ to the claimers of this step; a thread still looking for tasks of the
    // previous step sees another step number and takes none.
    state_.store(step << 40 | static_cast<std::uint64_t>(tasks) << 20, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  drain(step);
  // Wait for the tasks other threads claimed.
  const auto until = std::chrono::steady_clock::now() + kSpin;
  while (finished_.load(std::memory_order_acquire) < tasks &&
         std::chrono::steady_clock::now() < until)
    HYBRIDNAV_PAUSE();
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return finished_.load(std::memory_order_acquire) >= tasks; });
  fn_ = nullptr;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void parallelFor(WorkerPool* pool, int tasks, const std::function<void(int)>& fn) {
  if (pool) {
    pool->run(tasks, fn);
  } else {
    for (int t = 0; t < tasks; ++t) fn(t);
  }
}

}  // namespace hybridnav::nn
