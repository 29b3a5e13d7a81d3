#include "sim/primitives.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/height_field.h"
#include "sim/scene.h"

namespace ealio::sim {
namespace {

using Eigen::Vector3d;

Ray MakeRay(const Vector3d& o, const Vector3d& d) { return {o, d.normalized()}; }

TEST(Primitives, SphereFromOutsideAndInside) {
  SurfaceHit h;
  ASSERT_TRUE(IntersectSphere(MakeRay({-5, 0, 0}, {1, 0, 0}), {0, 0, 0}, 2.0, 0, 100, &h));
  EXPECT_NEAR(h.t, 3.0, 1e-12);
  EXPECT_NEAR(h.normal.x(), -1.0, 1e-12);
  // Off-centre: t = 5 - sqrt(r^2 - b^2).
  ASSERT_TRUE(IntersectSphere(MakeRay({-5, 1, 0}, {1, 0, 0}), {0, 0, 0}, 2.0, 0, 100, &h));
  EXPECT_NEAR(h.t, 5.0 - std::sqrt(3.0), 1e-12);
  ASSERT_TRUE(IntersectSphere(MakeRay({0, 0, 0}, {0, 0, 1}), {0, 0, 0}, 2.0, 0, 100, &h));
  EXPECT_NEAR(h.t, 2.0, 1e-12);
  EXPECT_NEAR(h.normal.z(), -1.0, 1e-12);  // faces the ray, from inside
  EXPECT_FALSE(IntersectSphere(MakeRay({-5, 2.1, 0}, {1, 0, 0}), {0, 0, 0}, 2.0, 0, 100, &h));
  EXPECT_FALSE(IntersectSphere(MakeRay({-5, 0, 0}, {1, 0, 0}), {0, 0, 0}, 2.0, 0, 2.9, &h));
}

TEST(Primitives, YawedBox) {
  SurfaceHit h;
  // Unit-half box rotated 45 deg: the corner points along x at distance sqrt(2).
  const double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4);
  ASSERT_TRUE(IntersectBox(MakeRay({-5, 0, 0}, {1, 0, 0}), {0, 0, 0}, {1, 1, 1}, c, s, 0, 100, &h));
  EXPECT_NEAR(h.t, 5.0 - std::sqrt(2.0), 1e-9);
  ASSERT_TRUE(
      IntersectBox(MakeRay({0, 0, 10}, {0, 0, -1}), {0, 0, 0}, {1, 1, 1}, c, s, 0, 100, &h));
  EXPECT_NEAR(h.t, 9.0, 1e-12);
  EXPECT_NEAR(h.normal.z(), 1.0, 1e-12);
  // From inside, the exit face.
  ASSERT_TRUE(IntersectBox(MakeRay({0, 0, 0}, {0, 0, 1}), {0, 0, 0}, {1, 1, 2}, 1, 0, 0, 100, &h));
  EXPECT_NEAR(h.t, 2.0, 1e-12);
  EXPECT_FALSE(
      IntersectBox(MakeRay({-5, 1.5, 0}, {1, 0, 0}), {0, 0, 0}, {1, 1, 1}, c, s, 0, 100, &h));
}

TEST(Primitives, CylinderSideCapAndBore) {
  SurfaceHit h;
  const Vector3d z = Vector3d::UnitZ();
  ASSERT_TRUE(
      IntersectCylinder(MakeRay({-5, 0, 1}, {1, 0, 0}), {0, 0, 0}, z, 0.5, 2, true, 0, 100, &h));
  EXPECT_NEAR(h.t, 4.5, 1e-12);
  ASSERT_TRUE(
      IntersectCylinder(MakeRay({0.1, 0, 5}, {0, 0, -1}), {0, 0, 0}, z, 0.5, 2, true, 0, 100, &h));
  EXPECT_NEAR(h.t, 3.0, 1e-12);  // top cap
  EXPECT_FALSE(IntersectCylinder(MakeRay({0.1, 0, 5}, {0, 0, -1}), {0, 0, 0}, z, 0.5, 2, false, 0,
                                 100, &h));  // open bore: through the hole
  // Horizontal bore of radius 3 along x, ray from the axis at 30 deg: t = 3 / sin(30).
  const Vector3d d(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
  ASSERT_TRUE(IntersectCylinder(MakeRay({10, 0, 0}, d), {0, 0, 0}, Vector3d::UnitX(), 3.0, 100,
                                false, 0, 100, &h));
  EXPECT_NEAR(h.t, 6.0, 1e-12);
  EXPECT_NEAR(h.normal.y(), -1.0, 1e-12);
  EXPECT_FALSE(IntersectCylinder(MakeRay({-5, 0, 3}, {1, 0, 0}), {0, 0, 0}, z, 0.5, 2, true, 0, 100,
                                 &h));  // above the top
}

TEST(Primitives, Triangle) {
  SurfaceHit h;
  ASSERT_TRUE(IntersectTriangle(MakeRay({0.2, 0.2, 3}, {0, 0, -1}), {0, 0, 0}, {1, 0, 0}, {0, 1, 0},
                                0, 100, &h));
  EXPECT_NEAR(h.t, 3.0, 1e-12);
  EXPECT_FALSE(IntersectTriangle(MakeRay({0.8, 0.8, 3}, {0, 0, -1}), {0, 0, 0}, {1, 0, 0},
                                 {0, 1, 0}, 0, 100, &h));
}

HeightField FlatGround(double slope_x) {
  HeightFieldParams p;
  p.min = {-20, -20};
  p.max = {20, 20};
  p.resolution = 0.5;
  p.roughness = 0.0;
  p.terrain.slope_x = slope_x;
  p.voids.push_back(GroundRegion{{10, 10}, {4, 4}, 0.0});
  return HeightField(p, 1);
}

TEST(HeightField, PlaneHitsMatchClosedFormAndVoidsReturnNothing) {
  const HeightField g = FlatGround(0.1);
  SurfaceHit h;
  // Ray from (x0, 0, 2) downward at 45 deg along +x hits z = 0.1 x: 2 - s = 0.1 (x0 + s).
  for (double x0 : {-10.0, -3.3, 0.0, 7.1}) {
    const Ray r = MakeRay({x0, 0.3, 2}, {1, 0, -1});
    ASSERT_TRUE(g.Intersect(r, 0, 100, &h)) << x0;
    const double s = (2.0 - 0.1 * x0) / 1.1;
    EXPECT_NEAR(h.t, s * std::sqrt(2.0), 1e-9) << x0;
    EXPECT_NEAR(std::abs(h.normal.dot(Vector3d(-0.1, 0, 1).normalized())), 1.0, 1e-9);
  }
  EXPECT_FALSE(g.Intersect(MakeRay({10, 10, 5}, {0, 0, -1}), 0, 100, &h));   // void (water)
  EXPECT_FALSE(g.Intersect(MakeRay({0, 0, 5}, {0.3, 0.2, 1}), 0, 100, &h));  // sky
  EXPECT_FALSE(g.Intersect(MakeRay({0, 0, 5}, {0, 0, -1}), 0, 3, &h));       // beyond t_max
  EXPECT_NEAR(g.HeightAt(3.0, -2.0), 0.3, 1e-12);
}

TEST(Scene, NearestOfManyAndMissReturnsNothing) {
  Scene scene;
  scene.AddBox({10, 0, 0}, {1, 4, 4}, 0.0, {0.5, 1.0});
  scene.AddSphere({5, 0, 0}, 0.5, {0.5, 1.0});
  scene.AddCylinder({20, 0, -2}, Vector3d::UnitZ(), 1.0, 4.0, true, {0.5, 1.0});
  for (int i = 0; i < 200; ++i) scene.AddSphere({30.0 + i, 50, 0}, 0.2, {0.5, 1.0});
  scene.Build();
  RayHit hit;
  ASSERT_TRUE(scene.Cast(MakeRay({0, 0, 0}, {1, 0, 0}), 0, 100, 1, &hit));
  EXPECT_NEAR(hit.range, 4.5, 1e-12);
  ASSERT_TRUE(scene.Cast(MakeRay({0, 1, 0}, {1, 0, 0}), 0, 100, 1, &hit));
  EXPECT_NEAR(hit.range, 9.5, 1e-12);
  ASSERT_TRUE(scene.Cast(MakeRay({15, 0, 0}, {1, 0, 0}), 0, 100, 1, &hit));
  EXPECT_NEAR(hit.range, 4.0, 1e-12);
  EXPECT_FALSE(scene.Cast(MakeRay({0, 0, 0}, {-1, 0.2, 0.1}), 0, 100, 1, &hit));
  EXPECT_FALSE(scene.Cast(MakeRay({0, 0, 0}, {0, 0, 1}), 0, 100, 1, &hit));
}

TEST(Scene, ScattererReturnsWithItsProbability) {
  Scene scene;
  scene.AddSphere({5, 0, 0}, 0.5, {0.3, 0.3});  // foliage
  scene.AddBox({10, 0, 0}, {1, 4, 4}, 0.0, {0.5, 1.0});
  scene.Build();
  int leaf = 0, wall = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    RayHit hit;
    ASSERT_TRUE(scene.Cast(MakeRay({0, 0, 0}, {1, 0, 0}), 0, 100, k, &hit));
    (hit.range < 5.0 ? leaf : wall)++;
  }
  EXPECT_NEAR(static_cast<double>(leaf) / n, 0.3, 0.03);
  EXPECT_EQ(leaf + wall, n);
  RayHit a, b;  // the same key decides the same way
  scene.Cast(MakeRay({0, 0, 0}, {1, 0, 0}), 0, 100, 77, &a);
  scene.Cast(MakeRay({0, 0, 0}, {1, 0, 0}), 0, 100, 77, &b);
  EXPECT_EQ(a.range, b.range);
}

TEST(Scene, RejectsBadInput) {
  Scene scene;
  EXPECT_THROW(scene.AddBox({0, 0, 0}, {1, -1, 1}, 0, {0.5, 1}), std::runtime_error);
  EXPECT_THROW(scene.AddSphere({0, 0, 0}, 1, {1.5, 1}), std::runtime_error);
  RayHit hit;
  scene.AddSphere({0, 0, 0}, 1, {0.5, 1});
  EXPECT_THROW(scene.Cast(MakeRay({5, 0, 0}, {-1, 0, 0}), 0, 100, 1, &hit), std::runtime_error);
  HeightFieldParams p;
  p.resolution = 0.0;
  EXPECT_THROW(HeightField(p, 1), std::runtime_error);
}

}  // namespace
}  // namespace ealio::sim
