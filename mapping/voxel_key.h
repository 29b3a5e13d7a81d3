// Integer voxel coordinates shared by the voxel map, the scan grid and downsampling.
//
// A point p falls in the voxel floor(p / size). Coordinates are limited to |key| < 2^30 so
// that neighbour arithmetic (key +- 1) and the hash never overflow; KeyOf reports points
// outside that range (and non-finite points) as having no key.
#pragma once

#include <cmath>
#include <cstdint>
#include <tuple>

#include <Eigen/Core>

namespace ealio::mapping {

struct VoxelKey {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;

  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator!=(const VoxelKey& o) const { return !(*this == o); }
  // Lexicographic (x, y, z): the deterministic order of every sort over keys in mapping/.
  bool operator<(const VoxelKey& o) const { return std::tie(x, y, z) < std::tie(o.x, o.y, o.z); }
  VoxelKey Offset(int dx, int dy, int dz) const { return {x + dx, y + dy, z + dz}; }
};

constexpr double kMaxKeyMagnitude = 1073741824.0;  // 2^30

// The key of p in a grid of cells of edge 1 / inv_size. False when p is non-finite or too
// far from the origin to be represented.
inline bool KeyOf(const Eigen::Vector3d& p, double inv_size, VoxelKey* key) {
  const double fx = std::floor(p.x() * inv_size);
  const double fy = std::floor(p.y() * inv_size);
  const double fz = std::floor(p.z() * inv_size);
  // The negated comparison also rejects NaN.
  if (!(std::abs(fx) < kMaxKeyMagnitude && std::abs(fy) < kMaxKeyMagnitude &&
        std::abs(fz) < kMaxKeyMagnitude)) {
    return false;
  }
  *key = {static_cast<std::int32_t>(fx), static_cast<std::int32_t>(fy),
          static_cast<std::int32_t>(fz)};
  return true;
}

// The usual spatial hash of Teschner et al. (2003): XOR of the coordinates times three large
// primes, computed in unsigned 64-bit arithmetic (wrap-around is intended).
inline std::uint64_t HashKey(const VoxelKey& k) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x)) * 73856093ULL) ^
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.y)) * 19349669ULL) ^
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.z)) * 83492791ULL);
}

// The centre of the voxel `k` in a grid of edge `size`.
inline Eigen::Vector3d VoxelCenter(const VoxelKey& k, double size) {
  return Eigen::Vector3d((k.x + 0.5) * size, (k.y + 0.5) * size, (k.z + 0.5) * size);
}

}  // namespace ealio::mapping
