#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <stdexcept>
#include <string>

#include <sched.h>

namespace ealio {
namespace {

// Set on the pool's workers and on a caller inside ForChunks: a nested loop runs inline
// instead of waiting for threads that are all busy with the outer one.
thread_local bool t_inside_loop = false;

}  // namespace

struct ThreadPool::Loop {
  const std::function<void(std::size_t, std::size_t)>* body = nullptr;
  std::size_t n = 0;
  std::size_t grain = 1;
  std::size_t chunks = 0;
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  std::size_t error_chunk = std::numeric_limits<std::size_t>::max();
};

int HardwareThreads() {
  // The cores this process may run on: under `taskset -c 1` that is one, whatever the machine.
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int ResolveThreadCount(int requested) {
  if (requested < 0) {
    throw std::invalid_argument("threads must be >= 0 (0: every core), got " +
                                std::to_string(requested));
  }
  return requested == 0 ? HardwareThreads() : requested;
}

std::size_t ThreadPool::NumChunks(std::size_t n, std::size_t grain) {
  const std::size_t g = std::max<std::size_t>(grain, 1);
  return (n + g - 1) / g;
}

ThreadPool::ThreadPool(int num_threads) {
  if (num_threads < 1) {
    throw std::invalid_argument("ThreadPool: num_threads must be >= 1, got " +
                                std::to_string(num_threads));
  }
  workers_.reserve(num_threads - 1);
  for (int i = 1; i < num_threads; ++i) workers_.emplace_back([this] { WorkerMain(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::RunChunks(Loop* loop) {
  for (;;) {
    const std::size_t c = loop->next.fetch_add(1, std::memory_order_relaxed);
    if (c >= loop->chunks) return;
    const std::size_t begin = c * loop->grain;
    const std::size_t end = std::min(loop->n, begin + loop->grain);
    try {
      (*loop->body)(begin, end);
    } catch (...) {
      std::lock_guard<std::mutex> lock(loop->error_mutex);
      if (c < loop->error_chunk) {
        loop->error_chunk = c;
        loop->error = std::current_exception();
      }
    }
  }
}

void ThreadPool::WorkerMain() {
  t_inside_loop = true;
  std::size_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (loop_ != nullptr && generation_ != seen); });
    if (stop_) return;
    seen = generation_;
    Loop* loop = loop_;
    ++workers_in_loop_;
    lock.unlock();
    RunChunks(loop);
    lock.lock();
    --workers_in_loop_;
    finished_.notify_all();
  }
}

void ThreadPool::ForChunks(std::size_t n, std::size_t grain,
                           const std::function<void(std::size_t, std::size_t)>& body) {
  Loop loop;
  loop.body = &body;
  loop.n = n;
  loop.grain = std::max<std::size_t>(grain, 1);
  loop.chunks = NumChunks(n, grain);
  const bool inline_only = workers_.empty() || loop.chunks <= 1 || t_inside_loop;
  if (inline_only) {
    RunChunks(&loop);
  } else {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      loop_ = &loop;
      ++generation_;
    }
    wake_.notify_all();
    t_inside_loop = true;
    RunChunks(&loop);
    t_inside_loop = false;
    // Every chunk has been taken once the caller's RunChunks returns; the loop may go once
    // no worker is still inside it.
    std::unique_lock<std::mutex> lock(mutex_);
    loop_ = nullptr;
    finished_.wait(lock, [&] { return workers_in_loop_ == 0; });
  }
  if (loop.error) std::rethrow_exception(loop.error);
}

}  // namespace ealio
