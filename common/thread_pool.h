#pragma once
/// @file
/// ThreadPool: a fixed set of worker threads running indexed parallel loops.

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace safedock {

/// Runs `ParallelFor(n, body)` loops on a fixed number of threads (the calling
/// thread included). Work items are claimed one at a time, so the assignment of
/// items to threads varies between runs: a body must only touch data of its own
/// index for results to be independent of the thread count. One loop at a time.
class ThreadPool {
 public:
  /// A pool of `num_threads` >= 1 threads in total (num_threads - 1 workers plus the
  /// caller). Throws std::invalid_argument for num_threads < 1.
  explicit ThreadPool(int num_threads);
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool();

  /// Total number of threads that run a loop.
  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls body(i) for every i in [0, n) and returns when all calls have returned.
  /// If calls throw, every index still runs and the exception of the smallest failing
  /// index is rethrown (so the error does not depend on scheduling).
  void ParallelFor(int n, const std::function<void(int)>& body);

 private:
  void WorkerLoop();
  void RunItems();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  const std::function<void(int)>* body_ = nullptr;
  int n_ = 0;
  int next_ = 0;
  int busy_ = 0;                 // workers still inside the current loop
  std::uint64_t generation_ = 0;  // incremented per loop
  bool stop_ = false;
  int error_index_ = -1;
  std::exception_ptr error_;
};

}  // namespace safedock
