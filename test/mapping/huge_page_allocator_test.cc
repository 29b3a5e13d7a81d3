#include "mapping/huge_page_allocator.h"

#include <cstdint>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

namespace ealio::mapping {
namespace {

// From 2 MB on, the storage starts on a huge-page boundary (the kernel may then back it with
// huge pages); the values are those of any vector, below and above the threshold.
TEST(HugePageAllocator, LargeArraysAreHugePageAlignedAndHoldTheirValues) {
  for (std::size_t n :
       {std::size_t{1}, std::size_t{1000}, kHugePageBytes / 4 + 1, 3 * kHugePageBytes / 4}) {
    std::vector<std::int32_t, HugePageAllocator<std::int32_t>> v(n, -1);
    std::iota(v.begin(), v.end(), 7);
    if (n * sizeof(std::int32_t) >= kHugePageBytes) {
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % kHugePageBytes, 0u) << n;
    }
    EXPECT_EQ(v.front(), 7);
    EXPECT_EQ(v.back(), static_cast<std::int32_t>(n) + 6);
    v.resize(2 * n, 3);  // reallocation through the allocator keeps the values
    EXPECT_EQ(v[n - 1], static_cast<std::int32_t>(n) + 6);
    EXPECT_EQ(v.back(), 3);
  }
}

TEST(HugePageAllocator, ImpossibleSizesThrowBadAlloc) {
  HugePageAllocator<double> a;
  EXPECT_THROW(a.allocate(static_cast<std::size_t>(-1) / 4), std::bad_alloc);
}

}  // namespace
}  // namespace ealio::mapping
