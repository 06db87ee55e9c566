#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace hybridnav::nn {

/// \brief A fixed set of threads that run the tasks of one parallel step together.
///
/// run(tasks, fn) calls fn(task) for task = 0 .. tasks-1 on the calling thread and the
/// pool's threads and returns once every task is done. Which thread runs which task is not
/// fixed, so a task must write only its own outputs: then the result of a step does not depend
/// on the number of threads, which is what makes lock-step training bit-identical for any
/// number of workers. Idle threads spin briefly (a step follows the previous one within
/// microseconds in a training loop), then sleep. The first exception a task throws is rethrown
/// by run() after the step has finished.
class WorkerPool {
 public:
  /// \brief `threads` >= 1 threads in all, the caller of run() included.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(threads_.size()) + 1; }
  /// \brief Most tasks of one step.
  static constexpr int kMaxTasks = (1 << 20) - 1;

  /// \brief Runs fn(0) .. fn(tasks - 1) in parallel and waits for all of them; InputError
  /// beyond kMaxTasks.
  void run(int tasks, const std::function<void(int)>& fn);

 private:
  void workerLoop();
  /// Runs tasks of step `step` until none is left; tasks of another step are not taken.
  void drain(std::uint64_t step);
  /// Claims the next task of step `step`: false when that step has none left or is over.
  bool claim(std::uint64_t step, int& task, int& tasks);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(int)>* fn_ = nullptr;
  /// The step being run, its task count and the next unclaimed task, in one word (24, 20 and
  /// 20 bits), so that a task is claimed only while its own step is posted.
  std::atomic<std::uint64_t> state_{0};
  std::uint64_t steps_ = 0;  ///< steps posted so far (the caller's)
  std::atomic<int> finished_{0};
  std::atomic<std::uint64_t> generation_{0};
  bool stop_ = false;
  std::exception_ptr error_;
};

/// \brief Runs fn(0) .. fn(tasks - 1) on `pool`, or in order on this thread when it is null.
void parallelFor(WorkerPool* pool, int tasks, const std::function<void(int)>& fn);

}  // namespace hybridnav::nn
