#include "core/parallel.h"

#include <atomic>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace ealio {
namespace {

// A floating-point sum is reduced per chunk and the chunks in order: the bits do not depend
// on how many threads ran them.
double ChunkedSum(ThreadPool* pool, const std::vector<double>& values, std::size_t grain) {
  std::vector<double> partial(ThreadPool::NumChunks(values.size(), grain), 0.0);
  pool->ForChunks(values.size(), grain, [&](std::size_t begin, std::size_t end) {
    double s = 0.0;
    for (std::size_t i = begin; i < end; ++i) s += values[i];
    partial[begin / grain] = s;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

TEST(ThreadPool, EveryIndexRunsOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.num_threads(), threads);
    for (std::size_t n : {0u, 1u, 7u, 64u, 1000u}) {
      std::vector<std::atomic<int>> hits(n);
      ParallelFor(&pool, n, 7, [&](std::size_t i) { hits[i].fetch_add(1); });
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 1) << threads << " " << i;
    }
  }
}

TEST(ThreadPool, ChunkedReductionIsBitIdenticalForAnyThreadCount) {
  std::vector<double> values(100000);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = std::sin(0.37 * i) * 1e3 + 1e-7 * i;
  ThreadPool one(1);
  const double reference = ChunkedSum(&one, values, 333);
  for (int threads : {2, 3, 4}) {
    ThreadPool pool(threads);
    for (int repeat = 0; repeat < 20; ++repeat)
      EXPECT_EQ(ChunkedSum(&pool, values, 333), reference);
  }
}

TEST(ThreadPool, NumChunksCoversTheRange) {
  EXPECT_EQ(ThreadPool::NumChunks(0, 8), 0u);
  EXPECT_EQ(ThreadPool::NumChunks(8, 8), 1u);
  EXPECT_EQ(ThreadPool::NumChunks(9, 8), 2u);
  EXPECT_EQ(ThreadPool::NumChunks(5, 0), 5u);  // a grain of 0 is taken as 1
}

TEST(ThreadPool, RethrowsTheExceptionOfTheLowestChunk) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    try {
      pool.ForChunks(100, 10, [](std::size_t begin, std::size_t) {
        if (begin >= 30) throw std::runtime_error("chunk " + std::to_string(begin / 10));
      });
      FAIL() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "chunk 3");
    }
    // The pool still works after a failed loop.
    std::atomic<int> count{0};
    ParallelFor(&pool, 50, 5, [&](std::size_t) { count.fetch_add(1); });
    EXPECT_EQ(count.load(), 50);
  }
}

TEST(ThreadPool, NestedLoopsRunInline) {
  ThreadPool pool(2);
  std::vector<std::atomic<int>> hits(20 * 30);
  ParallelFor(&pool, 20, 1, [&](std::size_t i) {
    ParallelFor(&pool, 30, 4, [&](std::size_t j) { hits[i * 30 + j].fetch_add(1); });
  });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
}

TEST(ThreadPool, RefusesBadThreadCounts) {
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
  EXPECT_THROW(ResolveThreadCount(-1), std::invalid_argument);
  EXPECT_EQ(ResolveThreadCount(3), 3);
  EXPECT_EQ(ResolveThreadCount(0), HardwareThreads());
  EXPECT_GE(HardwareThreads(), 1);
}

TEST(ParallelFor, RunsInlineWithoutAPool) {
  std::vector<int> order;
  ParallelFor(nullptr, 5, 2, [&](std::size_t i) { order.push_back(static_cast<int>(i)); });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace ealio
