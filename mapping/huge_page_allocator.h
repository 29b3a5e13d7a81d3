// A std::vector allocator for the voxel map's large arrays: an array of 2 MB or more is
// aligned to 2 MB and offered to the kernel for transparent huge pages (madvise). The map's
// searches touch a few bytes at random places of tens of megabytes (buckets, voxel records,
// point offsets); with 4 kB pages nearly every such touch also misses the TLB. Where the
// kernel has no transparent huge pages (or refuses), the memory is used as it is: only the
// speed differs, never a result.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ealio::mapping {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

// Raw storage for `bytes`; huge-page aligned and advised from kHugePageBytes on.
inline void* AllocateMaybeHuge(std::size_t bytes) {
  if (bytes < kHugePageBytes) {
    void* p = std::malloc(bytes);
    if (p == nullptr) throw std::bad_alloc();
    return p;
  }
  const std::size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  void* p = std::aligned_alloc(kHugePageBytes, rounded);
  if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);  // advice only: a refusal changes nothing but speed
#endif
  return p;
}

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <typename U>
  explicit HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_alloc();
    return static_cast<T*>(AllocateMaybeHuge(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t) { std::free(p); }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
  template <typename U>
  bool operator!=(const HugePageAllocator<U>&) const {
    return false;
  }
};

}  // namespace ealio::mapping
