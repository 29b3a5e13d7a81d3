// Rays and exact analytic ray-primitive intersections: sphere, yaw-oriented box, finite
// cylinder with any axis, triangle, axis-aligned bounding box (slab test).
//
// Every Intersect* returns the smallest ray parameter t in (t_min, t_max) at which the ray
// meets the surface, and the unit surface normal there turned to face the ray (so that
// -normal.dot(dir) is the cosine of the incidence angle, also for a ray from inside a
// cylinder, as in a tunnel).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ealio::sim {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir = Eigen::Vector3d::UnitX();  // unit length
};

struct SurfaceHit {
  double t = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

bool IntersectSphere(const Ray& ray, const Eigen::Vector3d& center, double radius, double t_min,
                     double t_max, SurfaceHit* hit);

// A box of half extents `half` centred at `center`, rotated by `yaw` about the world z axis
// (cos_yaw, sin_yaw given to avoid trigonometry per ray).
bool IntersectBox(const Ray& ray, const Eigen::Vector3d& center, const Eigen::Vector3d& half,
                  double cos_yaw, double sin_yaw, double t_min, double t_max, SurfaceHit* hit);

// A cylinder of `radius` around the segment base + s * axis, s in [0, length] (axis unit).
// With `capped`, the end discs are surfaces too; without, the tube is open (a tunnel bore).
bool IntersectCylinder(const Ray& ray, const Eigen::Vector3d& base, const Eigen::Vector3d& axis,
                       double radius, double length, bool capped, double t_min, double t_max,
                       SurfaceHit* hit);

// Moeller-Trumbore.
bool IntersectTriangle(const Ray& ray, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c, double t_min, double t_max, SurfaceHit* hit);

// Slab test with the precomputed component-wise inverse direction. On success [*t0, *t1] is
// the parameter interval inside the box clipped to [t_min, t_max].
bool IntersectAabb(const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_dir,
                   const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max, double t_min,
                   double t_max, double* t0, double* t1);

}  // namespace ealio::sim
