#include "mapping/voxel_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "mapping/direction_code.h"
#include "mapping/mapping_error.h"
#include "test/mapping/scenes.h"

namespace ealio::mapping {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

VoxelMapParams SmallParams(int capacity = 64, int buckets = 4096) {
  VoxelMapParams p;
  p.capacity = capacity;
  p.num_buckets = buckets;
  return p;
}

// n random points inside the voxel with key (0, 0, 0) of a 0.5 m map shifted by `origin`.
std::vector<Vector3d> PointsInVoxel(const Vector3d& corner, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.01, 0.49);
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) out.push_back(corner + Vector3d(uni(rng), uni(rng), uni(rng)));
  return out;
}

TEST(VoxelMapTest, RejectsBadParams) {
  auto bad = [](auto mutate) {
    VoxelMapParams p = SmallParams();
    mutate(&p);
    return p;
  };
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->voxel_size = 0.0; })}, MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->voxel_size = std::nan(""); })},
               MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->capacity = 0; })}, MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->num_buckets = 0; })}, MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->max_points_per_voxel = 0; })}, MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->min_points_for_covariance = 2; })},
               MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->min_points_for_covariance = 21; })},
               MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->plane_eigenvalues.x() = -1.0; })},
               MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->min_point_spacing = -0.1; })}, MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->min_point_spacing = std::nan(""); })},
               MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->replace_range_ratio = 0.5; })},
               MappingError);
  EXPECT_THROW(VoxelMap{bad([](VoxelMapParams* p) { p->replace_range_ratio = std::nan(""); })},
               MappingError);
  EXPECT_NO_THROW(VoxelMap{SmallParams()});
}

// A scan line across a voxel: points 1 cm apart along x, as a LiDAR lays them.
std::vector<Vector3d> ScanLine(double y, int n) {
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) out.emplace_back(0.01 + 0.01 * i, y, 0.25);
  return out;
}

TEST(VoxelMapTest, WithoutSpacingOneScanLineFillsAVoxel) {
  VoxelMap map(SmallParams());
  map.Insert(ScanLine(0.1, 40));
  const InsertStats s = map.Insert(ScanLine(0.4, 40));  // a second line, 30 cm away
  const Voxel* v = map.Find({0, 0, 0});
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(s.points_added, 0);
  for (int i = 0; i < v->num_points; ++i) EXPECT_NEAR(v->Point(i).y(), 0.1, 1e-6);
}

TEST(VoxelMapTest, SpacingLeavesRoomForTheLinesOfLaterScans) {
  VoxelMapParams params = SmallParams();
  params.min_point_spacing = 0.095;
  VoxelMap map(params);
  const InsertStats first = map.Insert(ScanLine(0.1, 40));
  // Of x = 0.01 ... 0.40 the line keeps 0.01, 0.11, 0.21 and 0.31, one point in ten.
  EXPECT_EQ(first.points_added, 4);
  EXPECT_EQ(first.points_crowded, 36);
  const InsertStats second = map.Insert(ScanLine(0.4, 40));
  EXPECT_EQ(second.points_added, 4);
  const Voxel* v = map.Find({0, 0, 0});
  ASSERT_NE(v, nullptr);
  ASSERT_EQ(v->num_points, 8);
  for (int i = 0; i < v->num_points; ++i) {
    for (int j = 0; j < i; ++j) EXPECT_GE((v->Point(i) - v->Point(j)).norm(), 0.095);
  }
  // The voxel's points now span the plane z = 0.25 in both directions: a plane, not a line.
  ASSERT_TRUE(v->has_covariance);
  EXPECT_NEAR(std::abs(v->normal.z()), 1.0, 1e-6);
}

VoxelMapParams RangedParams(double ratio) {
  VoxelMapParams p = SmallParams();
  p.max_points_per_voxel = 6;
  p.replace_range_ratio = ratio;
  return p;
}

// A full voxel of points on the plane z = 0.25, measured from 40 m, then a later scan of the
// same plane (z = 0.30: a visibly different set) measured from 8 m.
struct FarThenNear {
  std::vector<Vector3d> far = PointsInVoxel(Vector3d::Zero(), 6, 7);
  std::vector<Vector3d> near = PointsInVoxel(Vector3d::Zero(), 3, 8);
  FarThenNear() {
    for (Vector3d& p : far) p.z() = 0.25;
    for (Vector3d& p : near) p.z() = 0.30;
  }
};

TEST(VoxelMapTest, AFullVoxelTradesItsFarthestPointsForNearerOnes) {
  VoxelMap map(RangedParams(2.0));
  const FarThenNear pts;
  map.Insert(pts.far, Vector3d(40.0, 0.0, 0.0));
  const InsertStats s = map.Insert(pts.near, Vector3d(8.0, 0.0, 0.0));
  EXPECT_EQ(s.points_replacing, 3);
  EXPECT_EQ(s.points_added, 0);
  const Voxel* v = map.Find({0, 0, 0});
  ASSERT_NE(v, nullptr);
  ASSERT_EQ(v->num_points, 6);
  int near_points = 0;
  Vector3d mean = Vector3d::Zero();
  for (int i = 0; i < v->num_points; ++i) {
    near_points += std::abs(v->Point(i).z() - 0.30) < 1e-6;
    mean += v->Point(i) / v->num_points;
  }
  EXPECT_EQ(near_points, 3);
  // The moments are those of the points the voxel now holds.
  EXPECT_LT((v->mean - mean).norm(), 1e-6);
  Matrix3d scatter = Matrix3d::Zero();
  for (int i = 0; i < v->num_points; ++i) {
    scatter += (v->Point(i) - mean) * (v->Point(i) - mean).transpose();
  }
  EXPECT_LT((v->scatter - scatter).norm(), 1e-6);
}

TEST(VoxelMapTest, AFullVoxelKeepsItsPointsAgainstViewsNotNearEnough) {
  const FarThenNear pts;
  for (const double ratio : {0.0, 2.0}) {
    VoxelMap map(RangedParams(ratio));
    map.Insert(pts.far, Vector3d(40.0, 0.0, 0.0));
    // From 25 m: nearer, but not twice as near.
    const InsertStats s = map.Insert(pts.near, Vector3d(25.0, 0.0, 0.0));
    EXPECT_EQ(s.points_replacing, 0) << ratio;
    EXPECT_EQ(s.points_capped, 3) << ratio;
  }
  // Without an origin a scan's ranges are unknown: it does not replace, nor is it replaced.
  VoxelMap map(RangedParams(2.0));
  map.Insert(pts.far, Vector3d(40.0, 0.0, 0.0));
  EXPECT_EQ(map.Insert(pts.near).points_replacing, 0);
  VoxelMap unknown(RangedParams(2.0));
  unknown.Insert(pts.far);
  EXPECT_EQ(unknown.Insert(pts.near, Vector3d(8.0, 0.0, 0.0)).points_replacing, 0);
}

TEST(VoxelMapTest, AScanDoesNotReplaceItsOwnPoints) {
  VoxelMap map(RangedParams(2.0));
  std::vector<Vector3d> pts = PointsInVoxel(Vector3d::Zero(), 9, 9);
  const InsertStats s = map.Insert(pts, Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(s.points_added, 6);
  EXPECT_EQ(s.points_replacing, 0);
  EXPECT_EQ(s.points_capped, 3);
  EXPECT_THROW(map.Insert(pts, Vector3d(std::nan(""), 0.0, 0.0)), MappingError);
}

TEST(VoxelMapTest, InsertCreatesOneVoxelPerOccupiedCell) {
  VoxelMap map(SmallParams());
  const std::vector<Vector3d> pts = {
      {0.1, 0.1, 0.1}, {0.2, 0.3, 0.4}, {0.6, 0.1, 0.1}, {-0.1, 0.1, 0.1}};
  const InsertStats s = map.Insert(pts);
  EXPECT_EQ(s.created, 3);
  EXPECT_EQ(s.points_added, 4);
  EXPECT_EQ(map.size(), 3u);
  const Voxel* v = map.Find({0, 0, 0});
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->num_points, 2);
  EXPECT_TRUE(v->mean.isApprox(Vector3d(0.15, 0.2, 0.25), 1e-12));
  EXPECT_NEAR(v->Point(1).y(), 0.3, 1e-6);  // stored in single precision
  EXPECT_EQ(map.FindPoint({-0.05, 0.4, 0.4}), map.Find({-1, 0, 0}));
  EXPECT_EQ(map.Find({5, 5, 5}), nullptr);
  EXPECT_DOUBLE_EQ(v->confidence, 1.0);
  EXPECT_EQ(v->last_used, 1u);
  const InsertStats s2 = map.Insert({{0.3, 0.3, 0.3}});
  EXPECT_EQ(s2.updated, 1);
  EXPECT_EQ(s2.created, 0);
  EXPECT_EQ(map.Find({0, 0, 0})->num_points, 3);
  EXPECT_EQ(map.Find({0, 0, 0})->last_used, 2u);
}

TEST(VoxelMapTest, CapsThePointsOfAVoxel) {
  VoxelMap map(SmallParams());
  const std::vector<Vector3d> pts = PointsInVoxel(Vector3d::Zero(), 50, 1);
  const InsertStats s = map.Insert(pts);
  EXPECT_EQ(s.points_added, 20);
  EXPECT_EQ(s.points_capped, 30);
  const Voxel* v = map.Find({0, 0, 0});
  ASSERT_NE(v, nullptr);
  EXPECT_TRUE(v->full());
  const Vector3d mean_before = v->mean;
  const InsertStats s2 = map.Insert(PointsInVoxel(Vector3d::Zero(), 5, 2));
  EXPECT_EQ(s2.points_added, 0);
  EXPECT_EQ(s2.points_capped, 5);
  EXPECT_EQ(v->num_points, 20);
  EXPECT_EQ(v->mean, mean_before);
}

TEST(VoxelMapTest, IncrementalCovarianceEqualsBatchCovariance) {
  // Far from the origin, where sum(p p^T) - n mean mean^T would lose most of its digits.
  const Vector3d corner(20000.0, -15000.0, 350.0);
  VoxelMap map(SmallParams());
  const std::vector<Vector3d> pts = PointsInVoxel(corner, 20, 3);
  for (std::size_t i = 0; i < pts.size(); i += 3) {  // several calls of a few points
    map.Insert(std::vector<Vector3d>(pts.begin() + i, pts.begin() + std::min(i + 3, pts.size())));
  }
  VoxelKey key;
  ASSERT_TRUE(map.KeyOfPoint(pts[0], &key));
  const Voxel* v = map.Find(key);
  ASSERT_NE(v, nullptr);
  ASSERT_EQ(v->num_points, 20);

  // Two-pass batch reference, in the order the map stored the points (by index in a call).
  Vector3d mean = Vector3d::Zero();
  for (const Vector3d& p : pts) mean += (p - corner);
  mean = corner + mean / pts.size();
  Matrix3d cov = Matrix3d::Zero();
  for (const Vector3d& p : pts) cov += (p - mean) * (p - mean).transpose();
  cov /= (pts.size() - 1);
  EXPECT_LT((v->mean - mean).norm(), 1e-9);
  EXPECT_LT((v->Covariance() - cov).norm(), 1e-9 * cov.norm());
  EXPECT_TRUE(v->has_covariance);
}

TEST(VoxelMapTest, CovarianceNeedsMinPointsAndGivesThePlane) {
  VoxelMap map(SmallParams());
  // Points on the plane z = 0.25 inside voxel (0, 0, 0).
  const std::vector<Vector3d> plane = test::PlanePoints(
      Vector3d(0.25, 0.25, 0.25), Vector3d::UnitX(), Vector3d::UnitY(), 0.2, 20, 0.0, 4);
  map.Insert(std::vector<Vector3d>(plane.begin(), plane.begin() + 5));
  const Voxel* v = map.Find({0, 0, 0});
  ASSERT_NE(v, nullptr);
  EXPECT_FALSE(v->has_covariance);
  map.Insert({plane[5]});
  EXPECT_TRUE(v->has_covariance);
  map.Insert(std::vector<Vector3d>(plane.begin() + 6, plane.end()));
  EXPECT_NEAR(std::abs(v->normal.z()), 1.0, 1e-9);
  EXPECT_GT(v->planarity, 0.6);
  // Regularised: eigenvalue 1e-3 along the normal, 1 in the plane.
  EXPECT_NEAR(v->normal.dot(v->regularized_covariance * v->normal), 1e-3, 1e-12);
  EXPECT_NEAR(Vector3d::UnitX().dot(v->regularized_covariance * Vector3d::UnitX()), 1.0, 1e-9);
}

TEST(VoxelMapTest, HashCollisionReplacesTheOldVoxel) {
  VoxelMap map(SmallParams(/*capacity=*/8, /*buckets=*/1));  // every key shares bucket 0
  map.Insert(PointsInVoxel(Vector3d::Zero(), 10, 5));
  ASSERT_NE(map.Find({0, 0, 0}), nullptr);
  const InsertStats s = map.Insert(PointsInVoxel(Vector3d(3.0, 0.0, 0.0), 4, 6));
  EXPECT_EQ(s.replaced, 1);
  EXPECT_EQ(s.created, 0);
  EXPECT_EQ(s.evicted, 0);
  EXPECT_EQ(map.size(), 1u);
  EXPECT_EQ(map.Find({0, 0, 0}), nullptr);
  const Voxel* v = map.Find({6, 0, 0});
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->num_points, 4);  // a fresh voxel, nothing inherited
  EXPECT_FALSE(v->has_covariance);
  EXPECT_EQ(map.AllPoints().size(), 4u);
}

// Keys of distinct buckets, so that only the capacity decides.
std::vector<VoxelKey> KeysInDistinctBuckets(const VoxelMap& map, int n) {
  std::vector<VoxelKey> keys;
  std::vector<std::size_t> used;
  for (int x = 0; static_cast<int>(keys.size()) < n; ++x) {
    const VoxelKey k{x, 0, 0};
    if (std::find(used.begin(), used.end(), map.BucketIndex(k)) != used.end()) continue;
    used.push_back(map.BucketIndex(k));
    keys.push_back(k);
  }
  return keys;
}

Vector3d Inside(const VoxelKey& k, double size = 0.5) { return VoxelCenter(k, size); }

TEST(VoxelMapTest, EvictsTheLeastRecentlyUsedVoxelWhenFull) {
  VoxelMap map(SmallParams(/*capacity=*/3, /*buckets=*/4096));
  const std::vector<VoxelKey> k = KeysInDistinctBuckets(map, 4);
  map.Insert({Inside(k[0])});
  map.Insert({Inside(k[1])});
  map.Insert({Inside(k[2])});
  map.Insert({Inside(k[0])});  // k0 used again: k1 is now the least recent
  const InsertStats s = map.Insert({Inside(k[3])});
  EXPECT_EQ(s.created, 1);
  EXPECT_EQ(s.evicted, 1);
  EXPECT_EQ(s.replaced, 0);
  EXPECT_EQ(map.size(), 3u);
  EXPECT_NE(map.Find(k[0]), nullptr);
  EXPECT_EQ(map.Find(k[1]), nullptr);
  EXPECT_NE(map.Find(k[2]), nullptr);
  EXPECT_NE(map.Find(k[3]), nullptr);
  // The next new voxel evicts k2, then k0.
  map.Insert({Inside(k[1])});
  EXPECT_EQ(map.Find(k[2]), nullptr);
  EXPECT_NE(map.Find(k[0]), nullptr);
}

// FindPoints reads the compact per-slot copies of the keys and counts: through collisions,
// evictions, capped voxels and a non-power-of-two bucket count they must stay those of Find.
TEST(VoxelMapTest, FindPointsAgreesWithFindThroughReplacementAndEviction) {
  for (const int buckets : {64, 97}) {
    VoxelMapParams params = SmallParams(/*capacity=*/40, buckets);
    params.max_points_per_voxel = 6;
    VoxelMap map(params);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> uni(-3.0, 3.0);
    for (int scan = 0; scan < 30; ++scan) {
      std::vector<Vector3d> pts;
      for (int i = 0; i < 60; ++i) pts.emplace_back(uni(rng), uni(rng), uni(rng) * 0.3);
      map.Insert(pts);
      for (int x = -7; x <= 7; ++x) {
        for (int y = -7; y <= 7; ++y) {
          for (int z = -2; z <= 2; ++z) {
            const VoxelKey key{x, y, z};
            const Voxel* v = map.Find(key);
            const VoxelMap::Points p = map.FindPoints(key);
            ASSERT_EQ(p.count, v == nullptr ? 0 : v->num_points) << buckets << " " << scan;
            if (v != nullptr) {
              EXPECT_EQ(p.offsets, v->offsets);
            }
          }
        }
      }
    }
  }
}

TEST(VoxelMapTest, MemoryStaysFlatWhileNewVoxelsStreamThroughAFullMap) {
  VoxelMap map(SmallParams(/*capacity=*/100, /*buckets=*/1 << 12));
  std::vector<Vector3d> scan;
  std::size_t bytes_after_first = 0;
  int evicted = 0, replaced = 0;
  for (int s = 0; s < 400; ++s) {  // a robot driving along x: 50 new voxels a scan
    scan.clear();
    for (int i = 0; i < 50; ++i) scan.push_back(Vector3d(0.5 * (50 * s + i) + 0.25, 0.1, 0.1));
    const InsertStats st = map.Insert(scan);
    evicted += st.evicted;
    replaced += st.replaced;
    ASSERT_LE(map.size(), map.capacity());
    // Full (the capacity's slots all held) after the second scan; flat from then on.
    if (s == 2) bytes_after_first = map.MemoryBytes();
    if (s >= 2) {
      ASSERT_EQ(map.MemoryBytes(), bytes_after_first) << "scan " << s;
    }
  }
  EXPECT_EQ(map.size(), 100u);
  EXPECT_EQ(evicted + replaced, 400 * 50 - 100);  // every voxel beyond the capacity went
  // The newest voxels survive (the last scan's 50 at least, bar collisions among them).
  EXPECT_NE(map.FindPoint(scan.back()), nullptr);
}

TEST(VoxelMapTest, IgnoresNonFinitePoints) {
  VoxelMap map(SmallParams());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Vector3d> pts = PointsInVoxel(Vector3d::Zero(), 8, 7);
  pts.insert(pts.begin() + 3, Vector3d(nan, 0.1, 0.1));
  pts.push_back(Vector3d(0.1, inf, 0.1));
  pts.push_back(Vector3d(1e300, 0.0, 0.0));  // finite but beyond any voxel key
  const InsertStats s = map.Insert(pts);
  EXPECT_EQ(s.points_rejected, 3);
  EXPECT_EQ(s.points_added, 8);
  EXPECT_EQ(map.size(), 1u);
  const Voxel* v = map.Find({0, 0, 0});
  ASSERT_NE(v, nullptr);
  EXPECT_TRUE(v->mean.allFinite());
  EXPECT_TRUE(v->regularized_covariance.allFinite());
  EXPECT_EQ(map.FindPoint(Vector3d(nan, 0, 0)), nullptr);
}

TEST(VoxelMapTest, SameInputGivesTheSameMap) {
  const std::vector<Vector3d> pts = test::RoomPoints(Vector3d(4, 3, 2.5), 200.0, 8);
  VoxelMap a(SmallParams(100, 4096));  // collisions and evictions happen
  VoxelMap b(SmallParams(100, 4096));
  const InsertStats sa = a.Insert(pts);
  const InsertStats sb = b.Insert(pts);
  EXPECT_GT(sa.replaced, 0);
  EXPECT_GT(sa.evicted, 0);
  EXPECT_EQ(sa.replaced, sb.replaced);
  EXPECT_EQ(a.AllPoints(), b.AllPoints());
}

TEST(VoxelMapTest, VoxelsDoNotDependOnPointOrderBelowTheCap) {
  std::vector<Vector3d> pts = test::RoomPoints(Vector3d(4, 3, 2.5), 10.0, 8);
  VoxelMap a(SmallParams(2000, 1 << 14));
  VoxelMap b(SmallParams(2000, 1 << 14));
  ASSERT_EQ(a.Insert(pts).points_capped, 0);
  std::mt19937 rng(9);
  std::shuffle(pts.begin(), pts.end(), rng);
  b.Insert(pts);
  ASSERT_EQ(a.size(), b.size());
  a.ForEachVoxel([&b](const Voxel& va) {
    const Voxel* vb = b.Find(va.key);
    ASSERT_NE(vb, nullptr);
    EXPECT_EQ(va.num_points, vb->num_points);
    EXPECT_LT((va.mean - vb->mean).norm(), 1e-12);
  });
}

TEST(VoxelMapTest, ClearEmptiesAndTheMapIsReusable) {
  VoxelMap map(SmallParams(4, 64));
  map.Insert(test::RoomPoints(Vector3d(2, 2, 2), 10.0, 10));
  EXPECT_EQ(map.size(), 4u);
  const std::size_t bytes = map.MemoryBytes();
  map.Clear();
  EXPECT_TRUE(map.empty());
  EXPECT_TRUE(map.AllPoints().empty());
  EXPECT_EQ(map.MemoryBytes(), bytes);
  map.Insert({Vector3d(0.1, 0.1, 0.1)});
  EXPECT_EQ(map.size(), 1u);
  EXPECT_EQ(map.AllPoints().size(), 1u);
}

TEST(VoxelMapTest, ExportsEveryStoredPoint) {
  VoxelMap map(SmallParams(1000, 1 << 14));
  const std::vector<Vector3d> pts = {{0.1, 0.1, 0.1}, {1.3, -2.2, 0.7}, {-5.05, 3.3, 1.1}};
  map.Insert(pts);
  std::vector<Vector3d> out = map.AllPoints();
  ASSERT_EQ(out.size(), pts.size());
  for (const Vector3d& p : pts) {
    const bool found = std::any_of(out.begin(), out.end(),
                                   [&p](const Vector3d& q) { return (p - q).norm() < 1e-6; });
    EXPECT_TRUE(found) << p.transpose();
  }
  int count = 0;
  map.ForEachVoxel([&count](const Voxel& v) { count += v.num_points; });
  EXPECT_EQ(count, 3);
}

// The slots' memory grows with the voxels in use, up to the capacity, and then stays.
TEST(VoxelMapTest, MemoryGrowsWithTheVoxelsUsedUpToTheCapacity) {
  VoxelMap map(SmallParams(1000, 1 << 12));
  // Per voxel: the record and 20 points, each an offset and a stamp.
  const std::size_t per_voxel =
      sizeof(Voxel) + 20 * (sizeof(Eigen::Vector3f) + sizeof(std::uint32_t));
  EXPECT_GE(map.BytesPerVoxel(), per_voxel);
  EXPECT_LT(map.BytesPerVoxel(), per_voxel + 64);
  const std::size_t empty = map.MemoryBytes();
  EXPECT_LT(empty, 4096u * 4u + 1000u);  // the buckets and the object
  EXPECT_EQ(map.ReservedBytes(), empty + 1000u * map.BytesPerVoxel());
  // A row of 300 voxels a scan: the scratch of one call holds 300 (key, index) pairs.
  const std::size_t scratch = 512u * sizeof(std::pair<VoxelKey, std::int32_t>);
  int created = 0;
  for (int s = 0; s < 10; ++s) {
    std::vector<Vector3d> row;
    for (int i = 0; i < 300; ++i) row.push_back(Vector3d(0.5 * (300 * s + i) + 0.25, 0.1, 0.1));
    created += map.Insert(row).created;
    const std::size_t slots = std::min(created, 1000);
    EXPECT_GE(map.MemoryBytes(), empty + slots * map.BytesPerVoxel()) << s;
    EXPECT_LE(map.MemoryBytes(), empty + slots * map.BytesPerVoxel() + scratch) << s;
  }
  EXPECT_EQ(map.size(), 1000u);
  EXPECT_LE(map.MemoryBytes(), map.ReservedBytes() + scratch);
}

TEST(DirectionCodeTest, RoundTripsEveryDirectionWithinAFewThousandthsOfADegree) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vector3d> dirs = {Vector3d::UnitX(),  Vector3d::UnitY(),     Vector3d::UnitZ(),
                                -Vector3d::UnitX(), -Vector3d::UnitY(),    -Vector3d::UnitZ(),
                                Vector3d(1, 1, 0),  Vector3d(-1, 1, -1e-9)};
  for (int i = 0; i < 20000; ++i) dirs.push_back(Vector3d(g(rng), g(rng), g(rng)));
  double worst = 0.0;
  for (const Vector3d& d : dirs) {
    const std::uint32_t code = EncodeDirection(5.0 * d);
    ASSERT_NE(code, kUnknownDirection);
    Vector3d back;
    ASSERT_TRUE(DecodeDirection(code, &back));
    EXPECT_NEAR(back.norm(), 1.0, 1e-12);
    worst = std::max(worst, std::acos(std::min(1.0, back.dot(d.normalized()))));
  }
  EXPECT_LT(worst * 180.0 / M_PI, 0.01);
  Vector3d unused;
  EXPECT_EQ(EncodeDirection(Vector3d::Zero()), kUnknownDirection);
  EXPECT_EQ(EncodeDirection(Vector3d(std::nan(""), 0, 1)), kUnknownDirection);
  EXPECT_FALSE(DecodeDirection(kUnknownDirection, &unused));
}

TEST(VoxelMapTest, KeepsEachPointsBeamFromTheOriginItWasMeasuredFrom) {
  VoxelMapParams params = SmallParams();
  params.keep_beams = true;
  VoxelMap map(params);
  const Vector3d origin(-3.0, 1.0, 2.0);
  const std::vector<Vector3d> pts = PointsInVoxel(Vector3d::Zero(), 8, 5);
  map.Insert(pts, origin, RangeTrade::kRefused);
  const std::vector<Vector3d> later = PointsInVoxel(Vector3d::Zero(), 4, 6);
  map.Insert(later);  // no origin: no beam
  VoxelKey key;
  ASSERT_TRUE(map.KeyOfPoint(pts[0], &key));
  const VoxelMap::Points stored = map.FindPoints(key);
  ASSERT_EQ(stored.count, 12);
  ASSERT_NE(stored.beams, nullptr);
  for (int i = 0; i < stored.count; ++i) {
    Vector3d u;
    if (i >= 8) {
      EXPECT_EQ(stored.beams[i], kUnknownDirection);
      continue;
    }
    ASSERT_TRUE(DecodeDirection(stored.beams[i], &u));
    const Vector3d p = map.Find(key)->Point(i);
    EXPECT_GT(u.dot((p - origin).normalized()), std::cos(0.01 * M_PI / 180.0));
  }
  // Four bytes a point more than a map without them; a map without them holds none.
  VoxelMap plain(SmallParams());
  EXPECT_EQ(map.BytesPerVoxel(),
            plain.BytesPerVoxel() + params.max_points_per_voxel * sizeof(std::uint32_t));
  plain.Insert(pts, origin);
  EXPECT_EQ(plain.FindPoints(key).beams, nullptr);
}

TEST(VoxelMapTest, AnOriginWithoutTradeKeepsAFullVoxelAsItIs) {
  VoxelMapParams params = SmallParams();
  params.replace_range_ratio = 2.0;
  params.max_points_per_voxel = 4;
  params.min_points_for_covariance = 3;
  VoxelMap map(params);
  const std::vector<Vector3d> first = PointsInVoxel(Vector3d::Zero(), 4, 1);
  map.Insert(first, Vector3d(40.0, 0.0, 0.0));  // measured from 40 m
  const std::vector<Vector3d> near = PointsInVoxel(Vector3d::Zero(), 4, 2);
  const InsertStats refused = map.Insert(near, Vector3d(1.0, 0.0, 0.0), RangeTrade::kRefused);
  EXPECT_EQ(refused.points_replacing, 0);
  EXPECT_EQ(refused.points_capped, 4);
  const InsertStats allowed = map.Insert(near, Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(allowed.points_replacing, 4);
}

}  // namespace
}  // namespace ealio::mapping
