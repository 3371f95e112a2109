// A fixed pool of worker threads that runs one parallel-for at a time.
//
// Work is split into contiguous chunks by a static rule that depends only on the item
// count and the thread count, never on timing, so callers that keep per-item state get
// the same results whatever the thread count. The calling thread runs chunk 0.
//
// Hand-off is built for short, frequent jobs (one vectorised env step is ~100 us): workers
// and the caller spin briefly on atomics before falling back to a condition variable, so an
// idle pool sleeps but a busy one does not pay a futex round trip per job.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace copycat {

class ThreadPool {
 public:
  // num_threads >= 1 counts the calling thread: ThreadPool(1) runs everything inline.
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return num_threads_; }

  // Calls fn(begin, end) on disjoint chunks covering [0, n) and waits for all of them.
  // Exceptions thrown by fn are rethrown here (the first one). Not reentrant.
  void ParallelFor(int n, const std::function<void(int begin, int end)>& fn);

 private:
  void WorkerLoop(int worker_index);
  void RunChunk(int chunk);

  const int num_threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  std::atomic<uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
  int n_ = 0;
  const std::function<void(int, int)>* fn_ = nullptr;
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace copycat
