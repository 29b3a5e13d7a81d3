#include "lio/memory_retention.h"

#include <cstdlib>  // defines __GLIBC__ under glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace ealio::lio {

bool RetainFreedMemory() {
#if defined(__GLIBC__)
  // 32 MB is glibc's largest mmap threshold on 64-bit; the map's own arrays (tens of MB,
  // allocated once) stay mapped on their own.
  constexpr int kMmapThreshold = 32 << 20;
  constexpr int kTrimThreshold = 256 << 20;
  return mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1 &&
         mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
#else
  return false;
#endif
}

}  // namespace ealio::lio
