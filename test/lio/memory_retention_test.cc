#include "lio/memory_retention.h"

#include <cstdlib>  // defines __GLIBC__ under glibc
#include <cstring>

#include <gtest/gtest.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace ealio::lio {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizerAllocator = true;  // ASan's allocator ignores mallopt
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitizerAllocator = true;
#else
constexpr bool kSanitizerAllocator = false;
#endif
#else
constexpr bool kSanitizerAllocator = false;
#endif

#if defined(__GLIBC__)
// After RetainFreedMemory, a freed block of a few megabytes (a scan's buffers) stays with the
// allocator, where by default glibc would have unmapped it.
TEST(MemoryRetention, FreedScanSizedBlocksStayMapped) {
  if (kSanitizerAllocator) GTEST_SKIP() << "the sanitizer's allocator replaces glibc's";
  ASSERT_TRUE(RetainFreedMemory());
  constexpr std::size_t kBytes = 4u << 20;
  void* block = std::malloc(kBytes);
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBytes);
  const std::size_t mapped_before = mallinfo2().hblkhd;  // bytes in mmap-ed blocks
  std::free(block);
  const struct mallinfo2 after = mallinfo2();
  EXPECT_EQ(after.hblkhd, mapped_before);  // the block was not a separate mapping
  EXPECT_GE(after.fordblks, kBytes);       // its memory is free but kept
}
#else
TEST(MemoryRetention, ReportsThatTheSettingIsUnavailable) { EXPECT_FALSE(RetainFreedMemory()); }
#endif

}  // namespace
}  // namespace ealio::lio
