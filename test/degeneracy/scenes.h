// Simulated plane observations for the degeneracy tests: a closed room, a long corridor and a
// single flat floor scanned by ray casting from a known pose, with the surface normal at each
// hit. At the true pose every point-to-plane residual is zero, so
// H = sum J^T J there is the pure geometry of the scene.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/so3.h"
#include "factors/point_to_plane_factor.h"

namespace ealio::degeneracy::testing {

struct PlanePoint {
  Eigen::Vector3d p_world;
  Eigen::Vector3d normal_world;  // unit
};

struct Scene {
  std::vector<PlanePoint> points;
  Eigen::Matrix3d R_world_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_world_imu = Eigen::Vector3d::Zero();
  // The scene's own frame in the world (the corridor's axis is R_world_scene * x).
  Eigen::Matrix3d R_world_scene = Eigen::Matrix3d::Identity();

  Eigen::Vector3d Body(const PlanePoint& pt) const {
    return R_world_imu.transpose() * (pt.p_world - t_world_imu);
  }
};

// An axis-aligned rectangle of the scene frame: `fixed_axis` at `fixed_value`, the other two
// axes spanning [lo, hi]; normal along +-fixed_axis.
struct Face {
  int fixed_axis;
  double fixed_value;
  double normal_sign;
  Eigen::Vector3d lo, hi;
};

// The nearest hit of the ray c + t d (t in (0, max_range]) on the faces, in the scene frame.
inline bool CastRay(const std::vector<Face>& faces, const Eigen::Vector3d& c,
                    const Eigen::Vector3d& d, double max_range, PlanePoint* hit) {
  double best = max_range;
  bool found = false;
  for (const Face& f : faces) {
    const int a = f.fixed_axis;
    if (std::abs(d(a)) < 1e-12) continue;
    const double t = (f.fixed_value - c(a)) / d(a);
    if (t <= 0.0 || t >= best) continue;
    const Eigen::Vector3d p = c + t * d;
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      if (k != a && (p(k) < f.lo(k) || p(k) > f.hi(k))) inside = false;
    }
    if (!inside) continue;
    best = t;
    found = true;
    hit->p_world = p;
    hit->normal_world = Eigen::Vector3d::Zero();
    hit->normal_world(a) = f.normal_sign;
  }
  return found;
}

// A spinning-LiDAR-like scan: `n` rays from sensor position c (scene frame), azimuth uniform,
// elevation uniform in [-max_elevation, max_elevation]; the hits are mapped into the world by
// R_world_scene. Rays that hit nothing within max_range are lost, as on a real sensor.
inline std::vector<PlanePoint> ScanFaces(const std::vector<Face>& faces, const Eigen::Vector3d& c,
                                         int n, const Eigen::Matrix3d& R_world_scene,
                                         std::mt19937_64& rng, double max_range = 40.0,
                                         double max_elevation = 0.8) {
  std::uniform_real_distribution<double> azimuth(-3.141592653589793, 3.141592653589793);
  std::uniform_real_distribution<double> elevation(-max_elevation, max_elevation);
  std::vector<PlanePoint> out;
  for (int i = 0; i < n; ++i) {
    const double az = azimuth(rng), el = elevation(rng);
    const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    PlanePoint hit;
    if (!CastRay(faces, c, d, max_range, &hit)) continue;
    out.push_back({R_world_scene * hit.p_world, R_world_scene * hit.normal_world});
  }
  return out;
}

// Places the sensor at t_scene (scene frame), slightly rolled and yawed, and scans the faces.
inline void ScanFromPose(const std::vector<Face>& faces, const Eigen::Vector3d& t_scene, int n,
                         unsigned seed, Scene* scene) {
  std::mt19937_64 rng(seed);
  scene->R_world_imu = scene->R_world_scene * so3::Exp(Eigen::Vector3d(0.05, -0.03, 0.4));
  scene->t_world_imu = scene->R_world_scene * t_scene;
  scene->points = ScanFaces(faces, t_scene, n, scene->R_world_scene, rng);
}

// (a) An 8 x 6 x 3 m room, all six faces.
inline Scene ClosedRoom(int n = 3000, unsigned seed = 1) {
  Scene s;
  s.R_world_scene = so3::Exp(Eigen::Vector3d(0.0, 0.0, 0.2));
  const Eigen::Vector3d lo(-4, -3, 0), hi(4, 3, 3);
  std::vector<Face> faces;
  for (int a = 0; a < 3; ++a) {
    faces.push_back({a, lo(a), 1.0, lo, hi});
    faces.push_back({a, hi(a), -1.0, lo, hi});
  }
  ScanFromPose(faces, Eigen::Vector3d(0.7, -0.4, 1.2), n, seed, &s);
  return s;
}

// (b) A 60 m long, 2.4 m wide, 2.6 m high corridor along the scene's x axis (floor, ceiling,
// two walls, open ends), turned by 30 degrees of yaw in the world.
inline Scene Corridor(int n = 3000, unsigned seed = 2) {
  Scene s;
  s.R_world_scene = so3::Exp(Eigen::Vector3d(0.0, 0.0, 0.5235987755982988));
  const Eigen::Vector3d lo(-30, -1.2, 0), hi(30, 1.2, 2.6);
  const std::vector<Face> faces = {{1, lo(1), 1.0, lo, hi},
                                   {1, hi(1), -1.0, lo, hi},
                                   {2, lo(2), 1.0, lo, hi},
                                   {2, hi(2), -1.0, lo, hi}};
  ScanFromPose(faces, Eigen::Vector3d(0.3, 0.2, 1.1), n, seed, &s);
  return s;
}

// (c) A single 40 x 40 m floor, sensor 1.5 m above it.
inline Scene FlatPlane(int n = 3000, unsigned seed = 3) {
  Scene s;
  s.R_world_scene = so3::Exp(Eigen::Vector3d(0.0, 0.0, -0.3));
  const Eigen::Vector3d lo(-20, -20, 0), hi(20, 20, 0);
  ScanFromPose({{2, 0.0, 1.0, lo, hi}}, Eigen::Vector3d(1.0, -2.0, 1.5), n, seed, &s);
  return s;
}

// The point-to-plane terms of a scene, built with factors/point_to_plane_factor.h.
inline std::vector<factors::PointToPlaneTerm> PointToPlaneTerms(const Scene& s) {
  std::vector<factors::PointToPlaneTerm> terms;
  for (const PlanePoint& pt : s.points) {
    terms.push_back(factors::PointToPlaneTerm::Create(s.Body(pt), pt.normal_world, pt.p_world));
  }
  return terms;
}

// H = sum J^T J of the scene's point-to-plane residuals at the true pose, from the factors'
// analytic Jacobians (tangent [dp, dtheta] in the first 6 of 7 columns).
inline Eigen::Matrix<double, 6, 6> PointToPlaneHessian(const Scene& s) {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (const factors::PointToPlaneTerm& term : PointToPlaneTerms(s)) {
    double r = 0.0;
    Eigen::Matrix<double, 1, 7> J;
    term.Evaluate(s.R_world_imu, s.t_world_imu, &r, J.data());
    H += J.leftCols<6>().transpose() * J.leftCols<6>();
  }
  return H;
}

}  // namespace ealio::degeneracy::testing
