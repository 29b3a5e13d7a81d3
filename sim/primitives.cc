#include "sim/primitives.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ealio::sim {
namespace {

using Eigen::Vector3d;

// Records t and the normal turned towards the ray origin.
bool Accept(const Ray& ray, double t, const Vector3d& normal, SurfaceHit* hit) {
  hit->t = t;
  hit->normal = normal.dot(ray.dir) > 0.0 ? -normal : normal;
  return true;
}

}  // namespace

bool IntersectSphere(const Ray& ray, const Vector3d& center, double radius, double t_min,
                     double t_max, SurfaceHit* hit) {
  // |o + t d - c|^2 = r^2 with |d| = 1: t^2 + 2 b t + c = 0.
  const Vector3d oc = ray.origin - center;
  const double b = oc.dot(ray.dir);
  const double c = oc.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  double t = -b - s;
  if (t <= t_min) t = -b + s;
  if (t <= t_min || t >= t_max) return false;
  return Accept(ray, t, (oc + t * ray.dir) / radius, hit);
}

bool IntersectBox(const Ray& ray, const Vector3d& center, const Vector3d& half, double cos_yaw,
                  double sin_yaw, double t_min, double t_max, SurfaceHit* hit) {
  // Into the box frame: rotate by -yaw about z.
  const Vector3d d = ray.origin - center;
  const Vector3d o(cos_yaw * d.x() + sin_yaw * d.y(), -sin_yaw * d.x() + cos_yaw * d.y(), d.z());
  const Vector3d v(cos_yaw * ray.dir.x() + sin_yaw * ray.dir.y(),
                   -sin_yaw * ray.dir.x() + cos_yaw * ray.dir.y(), ray.dir.z());
  double t0 = t_min, t1 = t_max;
  int axis0 = -1, axis1 = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(v[k]) < 1e-15) {
      if (std::abs(o[k]) > half[k]) return false;
      continue;
    }
    double a = (-half[k] - o[k]) / v[k];
    double b = (half[k] - o[k]) / v[k];
    if (a > b) std::swap(a, b);
    if (a > t0) t0 = a, axis0 = k;
    if (b < t1) t1 = b, axis1 = k;
    if (t0 > t1) return false;
  }
  // Entering face if the entry is inside the interval, else the exit face (origin inside).
  double t;
  int axis;
  if (axis0 >= 0 && t0 > t_min) {
    t = t0, axis = axis0;
  } else if (axis1 >= 0 && t1 < t_max) {
    t = t1, axis = axis1;
  } else {
    return false;
  }
  Vector3d n_box = Vector3d::Zero();
  n_box[axis] = 1.0;
  const Vector3d n(cos_yaw * n_box.x() - sin_yaw * n_box.y(),
                   sin_yaw * n_box.x() + cos_yaw * n_box.y(), n_box.z());
  return Accept(ray, t, n, hit);
}

bool IntersectCylinder(const Ray& ray, const Vector3d& base, const Vector3d& axis, double radius,
                       double length, bool capped, double t_min, double t_max, SurfaceHit* hit) {
  const Vector3d oc = ray.origin - base;
  const double od = oc.dot(axis);
  const double dd = ray.dir.dot(axis);
  // Components perpendicular to the axis: |op + t dp|^2 = r^2.
  const Vector3d op = oc - od * axis;
  const Vector3d dp = ray.dir - dd * axis;
  const double a = dp.squaredNorm();
  double best = t_max;
  Vector3d best_n = Vector3d::Zero();
  bool found = false;
  if (a > 1e-18) {
    const double b = op.dot(dp);
    const double c = op.squaredNorm() - radius * radius;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      for (double t : {(-b - s) / a, (-b + s) / a}) {
        if (t <= t_min || t >= best) continue;
        const double h = od + t * dd;
        if (h < 0.0 || h > length) continue;
        best = t, best_n = (op + t * dp) / radius, found = true;
        break;  // the roots are ordered, the first valid one is the nearest
      }
    }
  }
  if (capped && std::abs(dd) > 1e-15) {
    for (double h : {0.0, length}) {
      const double t = (h - od) / dd;
      if (t <= t_min || t >= best) continue;
      if ((op + t * dp).squaredNorm() > radius * radius) continue;
      best = t, best_n = axis, found = true;
    }
  }
  if (!found) return false;
  return Accept(ray, best, best_n, hit);
}

bool IntersectTriangle(const Ray& ray, const Vector3d& a, const Vector3d& b, const Vector3d& c,
                       double t_min, double t_max, SurfaceHit* hit) {
  const Vector3d e1 = b - a;
  const Vector3d e2 = c - a;
  const Vector3d p = ray.dir.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-15) return false;
  const double inv = 1.0 / det;
  const Vector3d s = ray.origin - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Vector3d q = s.cross(e1);
  const double v = ray.dir.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  const double t = e2.dot(q) * inv;
  if (t <= t_min || t >= t_max) return false;
  return Accept(ray, t, e1.cross(e2).normalized(), hit);
}

bool IntersectAabb(const Vector3d& origin, const Vector3d& inv_dir, const Vector3d& box_min,
                   const Vector3d& box_max, double t_min, double t_max, double* t0, double* t1) {
  double lo = t_min, hi = t_max;
  for (int k = 0; k < 3; ++k) {
    double a = (box_min[k] - origin[k]) * inv_dir[k];
    double b = (box_max[k] - origin[k]) * inv_dir[k];
    if (a > b) std::swap(a, b);
    // A NaN (0 * inf: origin on a slab of a parallel ray) must not reject; std::max(lo, NaN)
    // and std::min(hi, NaN) return their first argument.
    lo = std::max(lo, a);
    hi = std::min(hi, b);
    if (lo > hi) return false;
  }
  *t0 = lo;
  *t1 = hi;
  return true;
}

}  // namespace ealio::sim
