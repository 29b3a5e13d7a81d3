#include "mapping/normals.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "mapping/mapping_error.h"
#include "test/mapping/scenes.h"

namespace ealio::mapping {
namespace {

using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

// Fraction of queries the estimator calls stably planar.
double StableFraction(const std::vector<MultiRadiusNormal>& normals) {
  int stable = 0;
  for (const MultiRadiusNormal& n : normals) stable += n.is_stable_plane;
  return normals.empty() ? 0.0 : static_cast<double>(stable) / normals.size();
}

TEST(NormalsTest, PlaneIsStableWithTheRightNormalTowardsTheViewpoint) {
  const Vector3d u = Vector3d(1, 0, 0.3).normalized();
  const Vector3d v = Vector3d::UnitY();
  const Vector3d w = u.cross(v).normalized();
  const std::vector<Vector3d> cloud =
      test::PlanePoints(Vector3d(0, 0, -2), u, v, 4.0, 20000, 0.01, 1);
  const std::vector<Vector3d> queries =
      test::PlanePoints(Vector3d(0, 0, -2), u, v, 2.5, 200, 0.0, 2);
  const MultiRadiusNormalEstimator est;
  const std::vector<MultiRadiusNormal> normals = est.Compute(queries, cloud, Vector3d::Zero());
  ASSERT_EQ(normals.size(), queries.size());
  for (const MultiRadiusNormal& n : normals) {
    ASSERT_TRUE(n.valid);
    EXPECT_TRUE(n.is_stable_plane);
    EXPECT_EQ(n.num_radii, 2);
    EXPECT_LT(n.max_angle, 3.0 * kPi / 180.0);
    EXPECT_GT(n.min_planarity, 0.99);
    EXPECT_GT(n.regions[0].num_neighbors, 10);
    EXPECT_GT(n.regions[1].num_neighbors, n.regions[0].num_neighbors);
    EXPECT_GT(std::abs(n.normal.dot(w)), 0.998);
    // Plane below the sensor at the origin: the normal points up, towards it.
    EXPECT_GT(n.normal.z(), 0.0);
    EXPECT_GT(n.regions[0].normal.dot(n.regions[1].normal), 0.99);
  }
}

TEST(NormalsTest, ThinCylinderIsNotAStablePlane) {
  const std::vector<Vector3d> cloud = test::CylinderPoints(Vector3d(3, 0, 0), 0.3, 3.0, 20000, 3);
  const std::vector<Vector3d> queries = test::CylinderPoints(Vector3d(3, 0, 0), 0.3, 1.5, 100, 4);
  const std::vector<MultiRadiusNormal> normals =
      MultiRadiusNormalEstimator().Compute(queries, cloud, Vector3d::Zero());
  EXPECT_EQ(StableFraction(normals), 0.0);
  for (const MultiRadiusNormal& n : normals) {
    EXPECT_TRUE(n.valid);
    EXPECT_LT(n.min_planarity, 0.9);
  }
}

TEST(NormalsTest, CornerIsUnstableNearTheEdgeAndStableFarFromIt) {
  const std::vector<Vector3d> cloud = test::CornerPoints(6.0, 30000, 5);
  const MultiRadiusNormalEstimator est;
  const Vector3d viewpoint(3, 3, 3);
  std::vector<Vector3d> near_edge, far_from_edge;
  for (double z = 1.5; z <= 4.5; z += 0.5) {
    near_edge.emplace_back(0.0, 0.1, z);  // on wall x = 0, 10 cm from the edge
    near_edge.emplace_back(0.6, 0.0, z);  // on wall y = 0, inside the 1 m region only
    far_from_edge.emplace_back(0.0, 3.0, z);
    far_from_edge.emplace_back(3.0, 0.0, z);
  }
  EXPECT_EQ(StableFraction(est.Compute(near_edge, cloud, viewpoint)), 0.0);
  const std::vector<MultiRadiusNormal> far = est.Compute(far_from_edge, cloud, viewpoint);
  EXPECT_EQ(StableFraction(far), 1.0);
  EXPECT_GT(far[0].normal.x(), 0.99);  // wall x = 0 seen from x > 0
  EXPECT_GT(far[1].normal.y(), 0.99);
  // At 0.6 m from the edge only the 1 m region reaches the other wall: the normals disagree.
  const MultiRadiusNormal mid = est.Compute({Vector3d(0.6, 0.0, 3.0)}, cloud, viewpoint)[0];
  EXPECT_GT(std::abs(mid.regions[0].normal.y()), 0.99);
  EXPECT_GT(mid.max_angle, 10.0 * kPi / 180.0);
}

// ComputeStable settles a query on its smallest region where that region cannot be stable,
// and otherwise gives what Compute gives: the same verdict and normal, over a room (planes),
// a corner, a thin cylinder and a volume of scattered points (foliage).
TEST(NormalsTest, ComputeStableGivesTheVerdictsOfCompute) {
  std::vector<Vector3d> cloud = test::CornerPoints(6.0, 30000, 5);
  const std::vector<Vector3d> cylinder =
      test::CylinderPoints(Vector3d(8, 0, 0), 0.3, 3.0, 20000, 3);
  cloud.insert(cloud.end(), cylinder.begin(), cylinder.end());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uni(0.0, 3.0);
  for (int i = 0; i < 20000; ++i) cloud.emplace_back(10 + uni(rng), uni(rng), uni(rng));
  std::vector<Vector3d> queries;
  for (int i = 0; i < 300; ++i) {
    queries.push_back(cloud[(i * 7919) % cloud.size()]);
  }
  const MultiRadiusNormalEstimator est;
  const Vector3d viewpoint(3, 3, 3);
  const std::vector<MultiRadiusNormal> full = est.Compute(queries, cloud, viewpoint);
  const std::vector<MultiRadiusNormal> screened = est.ComputeStable(queries, cloud, viewpoint);
  int stable = 0, settled_early = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    ASSERT_EQ(screened[i].is_stable_plane, full[i].is_stable_plane) << i;
    stable += full[i].is_stable_plane;
    settled_early += screened[i].regions[1].num_neighbors == 0;
    EXPECT_EQ(screened[i].regions[0].num_neighbors, full[i].regions[0].num_neighbors);
    if (full[i].is_stable_plane) {
      EXPECT_EQ(screened[i].normal, full[i].normal);
    }
    // A query that went on past its smallest region reuses it: every figure is Compute's.
    if (screened[i].regions[1].num_neighbors != 0) {
      for (int k = 0; k < full[i].num_radii; ++k) {
        EXPECT_EQ(screened[i].regions[k].normal, full[i].regions[k].normal) << i;
        EXPECT_EQ(screened[i].regions[k].planarity, full[i].regions[k].planarity) << i;
      }
      EXPECT_EQ(screened[i].max_angle, full[i].max_angle) << i;
      EXPECT_EQ(screened[i].min_planarity, full[i].min_planarity) << i;
    }
  }
  EXPECT_GT(stable, 50);          // the walls
  EXPECT_GT(settled_early, 100);  // the cylinder and the scattered volume
}

TEST(NormalsTest, SparseNeighbourhoodGivesNoNormal) {
  const std::vector<Vector3d> cloud = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0.1, 0.1, 0}};
  const MultiRadiusNormal n =
      MultiRadiusNormalEstimator().Compute({Vector3d(0.05, 0.05, 0)}, cloud)[0];
  EXPECT_FALSE(n.valid);
  EXPECT_FALSE(n.is_stable_plane);
  EXPECT_EQ(n.regions[0].num_neighbors, 4);
  EXPECT_FALSE(n.regions[0].valid);
}

TEST(NormalsTest, NonFiniteQueriesAndCloudPointsAreIgnored) {
  std::vector<Vector3d> cloud =
      test::PlanePoints(Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), 2.0, 4000, 0.0, 6);
  const MultiRadiusNormal clean =
      MultiRadiusNormalEstimator().Compute({Vector3d(0.1, 0.2, 0)}, cloud)[0];
  cloud.push_back(Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<MultiRadiusNormal> n =
      MultiRadiusNormalEstimator().Compute({Vector3d(0.1, 0.2, 0), Vector3d(nan, 0, 0)}, cloud);
  EXPECT_TRUE(n[0].is_stable_plane);
  EXPECT_EQ(n[0].regions[1].num_neighbors, clean.regions[1].num_neighbors);
  EXPECT_TRUE(n[0].normal.allFinite());
  EXPECT_FALSE(n[1].valid);
}

TEST(NormalsTest, RejectsBadParamsAndAcceptsAnyGrid) {
  NormalParams p;
  p.radii = {};
  EXPECT_THROW(MultiRadiusNormalEstimator{p}, MappingError);
  p.radii = {1.0, 0.5};
  EXPECT_THROW(MultiRadiusNormalEstimator{p}, MappingError);
  p.radii = {0.1, 0.2, 0.3, 0.4, 0.5};
  EXPECT_THROW(MultiRadiusNormalEstimator{p}, MappingError);
  p = NormalParams();
  p.max_angle_deg = 120.0;
  EXPECT_THROW(MultiRadiusNormalEstimator{p}, MappingError);
  // A grid of another cell size gives the same neighbourhoods.
  const std::vector<Vector3d> cloud =
      test::PlanePoints(Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), 2.0, 3000, 0.01, 8);
  const MultiRadiusNormalEstimator est;
  const MultiRadiusNormal a =
      est.ComputeOne(Vector3d(0.1, 0.1, 0), PointGrid(cloud, 0.3), Vector3d(0, 0, 1));
  const MultiRadiusNormal b =
      est.ComputeOne(Vector3d(0.1, 0.1, 0), PointGrid(cloud, 1.0), Vector3d(0, 0, 1));
  EXPECT_EQ(a.regions[0].num_neighbors, b.regions[0].num_neighbors);
  EXPECT_EQ(a.regions[1].num_neighbors, b.regions[1].num_neighbors);
  EXPECT_LT((a.normal - b.normal).norm(), 1e-9);
}

TEST(NormalsTest, ThreeRadiiAreSupported) {
  NormalParams p;
  p.radii = {0.3, 0.6, 1.2};
  const std::vector<Vector3d> cloud =
      test::PlanePoints(Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitZ(), 3.0, 20000, 0.0, 7);
  const MultiRadiusNormal n =
      MultiRadiusNormalEstimator(p).Compute({Vector3d(0.2, 0, 0.1)}, cloud, Vector3d(0, -5, 0))[0];
  EXPECT_EQ(n.num_radii, 3);
  EXPECT_TRUE(n.is_stable_plane);
  EXPECT_LT(n.normal.y(), -0.999);  // towards the viewpoint at y = -5
}

}  // namespace
}  // namespace ealio::mapping
