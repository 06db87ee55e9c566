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

void WorkerPool::drain() {
  for (;;) {
    const int task = next_.fetch_add(1, std::memory_order_acq_rel);
    if (task >= tasks_) return;
    try {
      (*fn_)(task);
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    if (finished_.fetch_add(1, std::memory_order_acq_rel) + 1 == tasks_) {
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
    drain();
  }
}

void WorkerPool::run(int tasks, const std::function<void(int)>& fn) {
  if (tasks <= 0) return;
  if (threads_.empty() || tasks == 1) {
    for (int t = 0; t < tasks; ++t) fn(t);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    fn_ = &fn;
    tasks_ = tasks;
    finished_.store(0, std::memory_order_relaxed);
    error_ = nullptr;
    next_.store(0, std::memory_order_release);  // publishes fn_ and tasks_ to task claimers
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  drain();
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
