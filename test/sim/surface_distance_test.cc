#include "sim/surface_distance.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "sim/height_field.h"
#include "sim/scene.h"
#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

using Eigen::Vector3d;

HeightFieldParams Ground(double slope_x) {
  HeightFieldParams p;
  p.min = {-20, -20};
  p.max = {20, 20};
  p.resolution = 0.5;
  p.roughness = 0.0;
  p.terrain.slope_x = slope_x;
  return p;
}

Scene GroundOnly(const HeightFieldParams& p) {
  Scene s;
  s.SetGround(HeightField(p, 1), Material{});
  s.Build();
  return s;
}

TEST(SurfaceDistance, SphereBoxAndCylinderInClosedForm) {
  EXPECT_NEAR(DistanceToSphere({0, 5, 3}, {0, 5, 2}, 0.3), 0.7, 1e-12);
  EXPECT_NEAR(DistanceToSphere({0, 5, 2.1}, {0, 5, 2}, 0.3), 0.2, 1e-12);  // inside
  const Vector3d c(0, 0, 1), half(1, 1, 1);
  EXPECT_NEAR(DistanceToBox({2.5, 0.3, 1.2}, c, half, 1, 0), 1.5, 1e-12);       // face
  EXPECT_NEAR(DistanceToBox({2, 2, 1}, c, half, 1, 0), std::sqrt(2.0), 1e-12);  // edge
  EXPECT_NEAR(DistanceToBox({2, 2, 3}, c, half, 1, 0), std::sqrt(3.0), 1e-12);  // corner
  EXPECT_NEAR(DistanceToBox({0.5, 0.1, 1.0}, c, half, 1, 0), 0.5, 1e-12);       // inside
  EXPECT_NEAR(DistanceToBox({0.2, 0.1, 1.9}, c, half, 1, 0), 0.1, 1e-12);       // inside, top
  // Yawed 45 deg: the vertical edge points along x at sqrt(2) from the centre.
  const double q = std::sqrt(0.5);
  EXPECT_NEAR(DistanceToBox({3, 0, 1}, c, half, q, q), 3.0 - std::sqrt(2.0), 1e-12);
  // Cylinder of radius 0.5 along z from (5, 0, 0), 3 m long.
  const Vector3d base(5, 0, 0), z(0, 0, 1);
  EXPECT_NEAR(DistanceToCylinder({6, 0, 1}, base, z, 0.5, 3, true), 0.5, 1e-12);      // side
  EXPECT_NEAR(DistanceToCylinder({5.1, 0, 1.5}, base, z, 0.5, 3, true), 0.4, 1e-12);  // inside
  EXPECT_NEAR(DistanceToCylinder({5, 0.2, 4}, base, z, 0.5, 3, true), 1.0, 1e-12);    // cap
  EXPECT_NEAR(DistanceToCylinder({5, 0, 2.9}, base, z, 0.5, 3, true), 0.1, 1e-12);    // in, cap
  // Open tube: inside it, the wall; beyond an end, the rim circle.
  EXPECT_NEAR(DistanceToCylinder({5, 0, 2.9}, base, z, 0.5, 3, false), 0.5, 1e-12);
  EXPECT_NEAR(DistanceToCylinder({5, 0, 4}, base, z, 0.5, 3, false), std::hypot(0.5, 1.0), 1e-12);
  // A tilted axis: a point 2 m out along the normal to the axis.
  const Vector3d axis = Vector3d(1, 0, 1).normalized();
  const Vector3d n = Vector3d(-1, 0, 1).normalized();
  EXPECT_NEAR(DistanceToCylinder(base + 1.0 * axis + 2.0 * n, base, axis, 0.5, 3, true), 1.5,
              1e-12);
}

TEST(SurfaceDistance, TriangleRegions) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_NEAR(DistanceToTriangle({0.2, 0.2, 0.5}, a, b, c), 0.5, 1e-12);       // face
  EXPECT_NEAR(DistanceToTriangle({-1, -1, 0}, a, b, c), std::sqrt(2), 1e-12);  // vertex a
  EXPECT_NEAR(DistanceToTriangle({0.5, -2, 0}, a, b, c), 2.0, 1e-12);          // edge ab
  EXPECT_NEAR(DistanceToTriangle({1, 1, 0}, a, b, c), std::sqrt(0.5), 1e-12);  // edge bc
}

TEST(SurfaceDistance, FlatAndSlopedGroundAreNormalDistances) {
  const Scene flat = GroundOnly(Ground(0.0));
  const SurfaceDistance d_flat(flat);
  EXPECT_NEAR(d_flat.Distance({1.3, 2.2, 0.7}), 0.7, 1e-9);
  EXPECT_NEAR(d_flat.Distance({-7.1, 3.05, -0.4}), 0.4, 1e-9);
  EXPECT_NEAR(d_flat.Distance({0.0, 0.0, 0.0}), 0.0, 1e-9);
  // On z = 0.2 x the distance is the normal one, |z - 0.2 x| / sqrt(1.04), not the vertical.
  const Scene sloped = GroundOnly(Ground(0.2));
  const SurfaceDistance d_sloped(sloped);
  for (const Vector3d& p : {Vector3d(3.3, 1.1, 1.0), Vector3d(-4.2, 7.7, -1.5)}) {
    EXPECT_NEAR(d_sloped.Distance(p), std::abs(p.z() - 0.2 * p.x()) / std::sqrt(1.04), 1e-9);
  }
}

TEST(SurfaceDistance, FarPointsAreCappedAndParamsChecked) {
  const Scene flat = GroundOnly(Ground(0.0));
  SurfaceDistanceParams params;
  params.max_distance = 2.0;
  EXPECT_DOUBLE_EQ(SurfaceDistance(flat, params).Distance({0, 0, 50}), 2.0);
  EXPECT_DOUBLE_EQ(SurfaceDistance(flat, params).Distance({500, 0, 0}), 2.0);
  params.max_distance = 0.0;
  EXPECT_THROW(SurfaceDistance(flat, params), SimError);
}

// A scene of every kind (rough-free undulating ground with a void, boxes, cylinders and a
// cloud of vegetation spheres that return rays only sometimes): the culled query equals the
// minimum over every primitive and every ground triangle.
TEST(SurfaceDistance, MatchesBruteForceOverAMixedScene) {
  HeightFieldParams g = Ground(0.05);
  g.terrain.undulations.push_back({0.4, 7.0, 0.3, 0.1});
  g.voids.push_back(GroundRegion{{6, -6}, {4, 3}, 0.0});
  Scene scene;
  scene.SetGround(HeightField(g, 1), Material{});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 6; ++i) {
    scene.AddBox({8 * u(rng), 8 * u(rng), 1 + u(rng)}, {1 + u(rng) * 0.5, 2, 1.5}, u(rng) * 3,
                 Material{});
    scene.AddCylinder({8 * u(rng), 8 * u(rng), 0}, Vector3d(0.2 * u(rng), 0.2 * u(rng), 1), 0.3, 4,
                      i % 2 == 0, Material{});
  }
  for (int i = 0; i < 300; ++i) {
    scene.AddSphere({-5 + 1.5 * u(rng), 5 + 1.5 * u(rng), 3 + u(rng)}, 0.1, Material{0.3, 0.2});
  }
  scene.AddCylinder({-15, 0, 2}, {1, 0, 0}, 3.0, 30, false, Material{});  // a tunnel bore
  scene.Build();
  const SurfaceDistance fast(scene);

  auto ground_height = [&](int i, int j) {
    return TerrainHeight(g.terrain, g.min.x() + i * g.resolution, g.min.y() + j * g.resolution);
  };
  auto brute = [&](const Vector3d& p) {
    double best = fast.params().max_distance;
    for (const Primitive& q : scene.primitives()) best = std::min(best, DistanceToPrimitive(p, q));
    const double r = g.resolution;
    for (int j = 0; j < 80; ++j) {
      for (int i = 0; i < 80; ++i) {
        const Eigen::Vector2d centre = g.min + Eigen::Vector2d(i + 0.5, j + 0.5) * r;
        if (g.voids[0].Contains(centre)) continue;
        const double x0 = g.min.x() + i * r, y0 = g.min.y() + j * r;
        const Vector3d p00(x0, y0, ground_height(i, j)), p10(x0 + r, y0, ground_height(i + 1, j)),
            p01(x0, y0 + r, ground_height(i, j + 1)),
            p11(x0 + r, y0 + r, ground_height(i + 1, j + 1));
        best = std::min(
            {best, DistanceToTriangle(p, p00, p10, p11), DistanceToTriangle(p, p00, p11, p01)});
      }
    }
    return best;
  };
  for (int k = 0; k < 300; ++k) {
    // Near the ground, in the crown cloud, over the void, and outside everything.
    Vector3d p(12 * u(rng), 12 * u(rng), 1.5 + 2.5 * u(rng));
    if (k % 4 == 1) p = Vector3d(-5 + 2 * u(rng), 5 + 2 * u(rng), 3 + 1.2 * u(rng));
    if (k % 4 == 2) p = Vector3d(6 + 2 * u(rng), -6 + 1.5 * u(rng), 0.5 * u(rng));
    if (k == 3) p = Vector3d(40, 40, 30);
    EXPECT_NEAR(fast.Distance(p), brute(p), 1e-9) << p.transpose();
  }
}

}  // namespace
}  // namespace ealio::sim
