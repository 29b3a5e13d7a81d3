// A second-order forward-mode jet: value, first and second derivative with respect to one
// variable (time). The trajectory is written once, templated on the scalar, and evaluated
// with Jet2 to get velocity, acceleration, angular velocity and angular acceleration exactly
// (to rounding) rather than by finite differences.
#pragma once

#include <cmath>

namespace ealio::sim {

struct Jet2 {
  double v = 0.0;   // f
  double d = 0.0;   // f'
  double dd = 0.0;  // f''
  Jet2() = default;
  Jet2(double value) : v(value) {}  // NOLINT: constants promote implicitly
  Jet2(double value, double d1, double d2) : v(value), d(d1), dd(d2) {}
};

inline Jet2 operator+(const Jet2& a, const Jet2& b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
inline Jet2 operator-(const Jet2& a, const Jet2& b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
inline Jet2 operator-(const Jet2& a) { return {-a.v, -a.d, -a.dd}; }
// (fg)' = f'g + fg',  (fg)'' = f''g + 2f'g' + fg''.
inline Jet2 operator*(const Jet2& a, const Jet2& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}
inline Jet2 operator*(double s, const Jet2& a) { return {s * a.v, s * a.d, s * a.dd}; }
inline Jet2 operator*(const Jet2& a, double s) { return s * a; }

// phi(f) for a scalar function with derivatives (p0, p1, p2) at f.v:
//   (phi o f)' = phi' f',  (phi o f)'' = phi'' f'^2 + phi' f''.
inline Jet2 Chain(const Jet2& f, double p0, double p1, double p2) {
  return {p0, p1 * f.d, p2 * f.d * f.d + p1 * f.dd};
}

inline Jet2 operator/(const Jet2& a, const Jet2& b) {
  const double inv = 1.0 / b.v;
  return a * Chain(b, inv, -inv * inv, 2.0 * inv * inv * inv);
}
inline Jet2 operator/(const Jet2& a, double s) { return (1.0 / s) * a; }

inline Jet2 sin(const Jet2& f) {
  const double s = std::sin(f.v), c = std::cos(f.v);
  return Chain(f, s, c, -s);
}
inline Jet2 cos(const Jet2& f) {
  const double s = std::sin(f.v), c = std::cos(f.v);
  return Chain(f, c, -s, -c);
}
inline Jet2 atan(const Jet2& f) {
  const double q = 1.0 / (1.0 + f.v * f.v);
  return Chain(f, std::atan(f.v), q, -2.0 * f.v * q * q);
}
inline Jet2 sqrt(const Jet2& f) {
  const double r = std::sqrt(f.v);
  return Chain(f, r, 0.5 / r, -0.25 / (r * f.v));
}
// atan2 through atan of the better-conditioned ratio: the derivatives agree with atan2's.
inline Jet2 atan2(const Jet2& y, const Jet2& x) {
  const double value = std::atan2(y.v, x.v);
  Jet2 r = std::abs(x.v) >= std::abs(y.v) ? atan(y / x) : -atan(x / y);
  r.v = value;
  return r;
}

inline double Value(double x) { return x; }
inline double Value(const Jet2& x) { return x.v; }

}  // namespace ealio::sim
