// Data-parallel loops with answers that do not depend on the thread count.
//
// A loop over [0, n) is cut into chunks of a fixed `grain` (never into one chunk per thread),
// and the threads take the chunks in any order. A body that writes only the outputs of its own
// indices, or a reduction that combines per-chunk results in chunk order, therefore computes
// the same bits with 1, 2 or 16 threads: that is what keeps a run deterministic.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ealio {

// The cores this process may run on (its CPU affinity; at least 1).
int HardwareThreads();

// `requested` threads, 0 meaning every core (HardwareThreads()). Negative values throw
// std::invalid_argument.
int ResolveThreadCount(int requested);

class ThreadPool {
 public:
  // `num_threads` counts the caller: 1 starts no thread and runs every loop on the caller.
  // Throws std::invalid_argument below 1.
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls body(begin, end) for the chunks [0, g), [g, 2g), ... of [0, n) (g = max(grain, 1)),
  // on the pool's threads and the caller's, and returns when all are done. An exception thrown
  // by a body is rethrown here: the one of the lowest chunk, whatever the thread count. One
  // loop at a time; a body that starts another loop on the same pool runs it on its own thread.
  void ForChunks(std::size_t n, std::size_t grain,
                 const std::function<void(std::size_t, std::size_t)>& body);

  // The number of chunks ForChunks cuts [0, n) into: the size of a per-chunk result array.
  static std::size_t NumChunks(std::size_t n, std::size_t grain);

 private:
  struct Loop;
  void WorkerMain();
  static void RunChunks(Loop* loop);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;      // a new loop, or the end
  std::condition_variable finished_;  // a worker left the loop
  Loop* loop_ = nullptr;              // the loop being run, guarded by mutex_
  std::size_t generation_ = 0;        // counts loops, so a worker joins each once
  int workers_in_loop_ = 0;
  bool stop_ = false;
};

// ThreadPool::ForChunks over `pool`; without a pool, the same chunks in order on the caller.
template <class Body>
void ForChunks(ThreadPool* pool, std::size_t n, std::size_t grain, Body&& body) {
  if (pool != nullptr) {
    pool->ForChunks(n, grain, body);
    return;
  }
  const std::size_t g = grain > 0 ? grain : 1;
  for (std::size_t begin = 0; begin < n; begin += g) body(begin, begin + g < n ? begin + g : n);
}

// body(i) for every i in [0, n), over `pool` (inline when pool is null), in chunks of `grain`.
template <class Body>
void ParallelFor(ThreadPool* pool, std::size_t n, std::size_t grain, Body&& body) {
  ForChunks(pool, n, grain, [&body](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) body(i);
  });
}

}  // namespace ealio
