// Unit vectors in 32 bits: the octahedral encoding (the sphere folded onto the octahedron
// |x| + |y| + |z| = 1, whose two free coordinates are kept in 16 bits each). Within about
// 0.003 deg of the input anywhere on the sphere, for 4 bytes where three floats take 12.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace ealio::mapping {

// No direction: what EncodeDirection never returns (both halves at -32768).
constexpr std::uint32_t kUnknownDirection = 0x80008000u;

namespace direction_code_detail {
inline double SignOf(double v) { return v < 0.0 ? -1.0 : 1.0; }
// The fold between the octahedron's lower half and the square's corners: its own inverse, so
// encoding and decoding both apply it.
inline void Fold(double* x, double* y) {
  const double fx = (1.0 - std::abs(*y)) * SignOf(*x);
  *y = (1.0 - std::abs(*x)) * SignOf(*y);
  *x = fx;
}
inline std::uint32_t Quantize(double v) {
  const long q = std::lround(std::clamp(v, -1.0, 1.0) * 32767.0);
  return static_cast<std::uint16_t>(static_cast<std::int16_t>(q));
}
inline double Dequantize(std::uint32_t bits) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(bits)) / 32767.0;
}
}  // namespace direction_code_detail

// `d` need not be unit; a zero or non-finite `d` gives kUnknownDirection.
inline std::uint32_t EncodeDirection(const Eigen::Vector3d& d) {
  using namespace direction_code_detail;
  const double l1 = d.cwiseAbs().sum();
  if (!(l1 > 0.0) || !std::isfinite(l1)) return kUnknownDirection;
  double x = d.x() / l1, y = d.y() / l1;
  if (d.z() < 0.0) Fold(&x, &y);  // the lower half folds over the upper one's edges
  return (Quantize(x) << 16) | Quantize(y);
}

// The unit vector of a code; false for kUnknownDirection.
inline bool DecodeDirection(std::uint32_t code, Eigen::Vector3d* d) {
  using namespace direction_code_detail;
  if (code == kUnknownDirection) return false;
  double x = Dequantize(code >> 16), y = Dequantize(code & 0xffffu);
  const double z = 1.0 - std::abs(x) - std::abs(y);
  if (z < 0.0) Fold(&x, &y);
  *d = Eigen::Vector3d(x, y, z).normalized();
  return true;
}

}  // namespace ealio::mapping
