// Synthetic point sets for the mapping tests: planes, a cylinder, a corner, a room. Seeded,
// so every run sees the same points.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ealio::mapping::test {

// Uniform points on the square [-half, half]^2 of the plane through `origin` spanned by the
// unit vectors u, v, with Gaussian noise of `sigma` along u x v.
inline std::vector<Eigen::Vector3d> PlanePoints(const Eigen::Vector3d& origin,
                                                const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                                                double half, int n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-half, half);
  std::normal_distribution<double> noise(0.0, sigma > 0.0 ? sigma : 1.0);
  const Eigen::Vector3d w = u.cross(v).normalized();
  std::vector<Eigen::Vector3d> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double a = uni(rng);
    const double b = uni(rng);
    const double c = sigma > 0.0 ? noise(rng) : 0.0;
    out.push_back(origin + a * u + b * v + c * w);
  }
  return out;
}

// Points on a vertical cylinder (axis z through `base`) of `radius` and height 2 * half_h.
inline std::vector<Eigen::Vector3d> CylinderPoints(const Eigen::Vector3d& base, double radius,
                                                   double half_h, int n, unsigned seed) {
  std::mt19937 rng(seed);
  constexpr double kPi = 3.14159265358979323846;
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> height(-half_h, half_h);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double t = angle(rng);
    out.push_back(base + Eigen::Vector3d(radius * std::cos(t), radius * std::sin(t), height(rng)));
  }
  return out;
}

// Two perpendicular walls x = 0 (y >= 0) and y = 0 (x >= 0) meeting along the z axis, each
// `extent` wide and high, `n_each` points on each.
inline std::vector<Eigen::Vector3d> CornerPoints(double extent, int n_each, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> along(0.0, extent);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n_each; ++i) out.emplace_back(0.0, along(rng), along(rng));
  for (int i = 0; i < n_each; ++i) out.emplace_back(along(rng), 0.0, along(rng));
  return out;
}

// The inside of an axis-aligned box room [0, size]^3: floor, ceiling and four walls, with
// `density` points per square metre.
inline std::vector<Eigen::Vector3d> RoomPoints(const Eigen::Vector3d& size, double density,
                                               unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3;
    const int b = (axis + 2) % 3;
    const int n = static_cast<int>(density * size(a) * size(b));
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n; ++i) {
        Eigen::Vector3d p;
        p(axis) = side * size(axis);
        p(a) = uni(rng) * size(a);
        p(b) = uni(rng) * size(b);
        out.push_back(p);
      }
    }
  }
  return out;
}

// The world's points as a sensor at `T_world_sensor` sees them.
inline std::vector<Eigen::Vector3d> SeenFrom(const std::vector<Eigen::Vector3d>& world,
                                             const Eigen::Isometry3d& T_world_sensor) {
  const Eigen::Isometry3d T_sensor_world = T_world_sensor.inverse();
  std::vector<Eigen::Vector3d> out;
  out.reserve(world.size());
  for (const Eigen::Vector3d& p : world) out.push_back(T_sensor_world * p);
  return out;
}

}  // namespace ealio::mapping::test
