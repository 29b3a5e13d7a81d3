#include "mapping/correspondence.h"

#include <algorithm>
#include <array>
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

VoxelMapParams MapParams() {
  VoxelMapParams p;
  p.capacity = 20000;
  p.num_buckets = 1 << 18;
  return p;
}

TEST(CorrespondenceTest, RejectsBadParams) {
  VoxelMap map(MapParams());
  CorrespondenceParams p;
  p.plane_radius = 0.6;  // beyond the voxel size
  EXPECT_THROW(CorrespondenceSearch(map, p), MappingError);
  p = CorrespondenceParams();
  p.plane_k = 17;
  EXPECT_THROW(CorrespondenceSearch(map, p), MappingError);
  p = CorrespondenceParams();
  p.plane_max_residual = 0.0;
  EXPECT_THROW(CorrespondenceSearch(map, p), MappingError);
}

TEST(CorrespondenceTest, TiltedPlaneGivesItsPlaneAndGicpTarget) {
  const Vector3d u = Vector3d(1, 0.2, 0.4).normalized();
  const Vector3d v = u.cross(Vector3d::UnitZ()).normalized();
  const Vector3d n = u.cross(v).normalized();
  const Vector3d origin(10, -4, 1);
  VoxelMap map(MapParams());
  map.Insert(test::PlanePoints(origin, u, v, 5.0, 40000, 0.0, 1));
  const CorrespondenceSearch search(map, CorrespondenceParams());
  const Vector3d viewpoint = origin + 3.0 * n;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uni(-3.0, 3.0);
  int planes = 0;
  for (int i = 0; i < 200; ++i) {
    const double off = 0.1 * uni(rng) / 3.0;  // up to 10 cm off the plane
    const Vector3d q = origin + uni(rng) * u + uni(rng) * v + off * n;
    PlaneTarget plane;
    if (search.FindPlane(q, viewpoint, &plane)) {
      ++planes;
      EXPECT_GT(plane.normal.dot(n), 0.999);  // oriented towards the viewpoint
      EXPECT_NEAR(plane.SignedDistance(q), off, 2e-3);
      EXPECT_NEAR(plane.SignedDistance(origin), 0.0, 2e-3);
      EXPECT_LT(plane.max_residual, 1e-3);
      EXPECT_EQ(plane.num_points, 5);
      EXPECT_LT((plane.nearest - q).norm(), 0.5);
    }
    GicpTarget g;
    ASSERT_TRUE(search.FindGicpTarget(q, &g));
    EXPECT_NEAR(n.dot(g.mean - origin), 0.0, 1e-6);  // the mean lies on the plane
    EXPECT_LT((g.mean - q).norm(), 1.5 * std::sqrt(3.0) * 0.5);
    EXPECT_NEAR(n.dot(g.covariance * n), 1e-3, 1e-6);
    EXPECT_DOUBLE_EQ(g.confidence, 1.0);
  }
  EXPECT_GT(planes, 190);
}

TEST(CorrespondenceTest, RoomWallsAreTellApart) {
  const Vector3d size(8, 6, 3);
  VoxelMap map(MapParams());
  map.Insert(test::RoomPoints(size, 200.0, 3));
  const CorrespondenceSearch search(map, CorrespondenceParams());
  const Vector3d centre = size / 2;
  struct Case {
    Vector3d q, normal;
  };
  const Case cases[] = {{{0.05, 3.0, 1.5}, {1, 0, 0}}, {{7.9, 2.2, 1.1}, {-1, 0, 0}},
                        {{4.0, 0.03, 1.7}, {0, 1, 0}}, {{3.1, 5.96, 0.8}, {0, -1, 0}},
                        {{5.5, 2.5, 0.02}, {0, 0, 1}}, {{2.5, 1.5, 2.95}, {0, 0, -1}}};
  for (const Case& c : cases) {
    PlaneTarget plane;
    ASSERT_TRUE(search.FindPlane(c.q, centre, &plane)) << c.q.transpose();
    EXPECT_GT(plane.normal.dot(c.normal), 0.999) << c.q.transpose();
    GicpTarget g;
    ASSERT_TRUE(search.FindGicpTarget(c.q, &g));
    EXPECT_NEAR(std::abs(c.normal.dot(g.voxel->normal)), 1.0, 1e-6);
  }
}

TEST(CorrespondenceTest, CanonicalOrientationWithoutViewpoint) {
  VoxelMap map(MapParams());
  map.Insert(
      test::PlanePoints(Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), 2.0, 5000, 0.0, 4));
  const CorrespondenceSearch search(map, CorrespondenceParams());
  PlaneTarget a, b;
  ASSERT_TRUE(search.FindPlane(Vector3d(0.3, 0.2, 0.05), &a));
  ASSERT_TRUE(search.FindPlane(Vector3d(0.3, 0.2, -0.05), &b));
  EXPECT_GT(a.normal.z(), 0.999);
  EXPECT_GT(b.normal.z(), 0.999);
  EXPECT_NEAR(b.SignedDistance(Vector3d(0.3, 0.2, -0.05)), -0.05, 1e-6);
}

TEST(CorrespondenceTest, NoTargetsInAnEmptyMapFarAwayOrForNaN) {
  VoxelMap map(MapParams());
  const CorrespondenceSearch search(map, CorrespondenceParams());
  PlaneTarget plane;
  GicpTarget g;
  EXPECT_FALSE(search.FindPlane(Vector3d(1, 2, 3), &plane));
  EXPECT_FALSE(plane.valid);
  EXPECT_FALSE(search.FindGicpTarget(Vector3d(1, 2, 3), &g));
  map.Insert(
      test::PlanePoints(Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), 2.0, 5000, 0.0, 5));
  EXPECT_FALSE(search.FindPlane(Vector3d(0, 0, 3.0), &plane));
  EXPECT_FALSE(search.FindGicpTarget(Vector3d(0, 0, 3.0), &g));
  const Vector3d nan(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  EXPECT_FALSE(search.FindPlane(nan, &plane));
  EXPECT_FALSE(search.FindGicpTarget(nan, &g));
}

TEST(CorrespondenceTest, ScatteredNeighboursFailThePlaneTest) {
  VoxelMap map(MapParams());
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> uni(0.0, 2.0);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 2000; ++i) pts.emplace_back(uni(rng), uni(rng), uni(rng));
  map.Insert(pts);
  CorrespondenceParams params;
  params.plane_max_residual = 0.02;
  const CorrespondenceSearch search(map, params);
  int accepted = 0;
  for (int i = 0; i < 100; ++i) {
    PlaneTarget plane;
    const Vector3d q(uni(rng), uni(rng), uni(rng));
    accepted += search.FindPlane(q, &plane);
    if (plane.num_points == 5) {
      EXPECT_EQ(plane.valid, plane.max_residual <= 0.02);
    }
  }
  EXPECT_LT(accepted, 20);
  // A plane with 5 mm noise through the same region passes the same test.
  VoxelMap flat(MapParams());
  flat.Insert(test::PlanePoints(Vector3d(1, 1, 1), Vector3d::UnitX(), Vector3d::UnitY(), 1.0, 2000,
                                0.005, 10));
  const CorrespondenceSearch flat_search(flat, params);
  int flat_accepted = 0;
  for (int i = 0; i < 100; ++i) {
    PlaneTarget plane;
    flat_accepted +=
        flat_search.FindPlane(Vector3d(0.5 + 0.5 * uni(rng), 0.5 + 0.5 * uni(rng), 1), &plane);
  }
  EXPECT_GT(flat_accepted, 95);
}

// Scan lines across the corner of a floor (z = 0) and a wall (y = 0), one every 0.4 m along
// the corner (x), each sampled every 2 cm: the five neighbours of a point near the corner lie
// on one line, and the plane through that line (normal +x) cuts both surfaces.
std::vector<Vector3d> ScanLinesAcrossACorner() {
  std::vector<Vector3d> pts;
  for (int line = 0; line < 20; ++line) {
    const double x = 0.4 * line + 0.01;
    for (int i = 0; i < 50; ++i) {
      pts.emplace_back(x, 0.02 * i + 0.01, 0.0);  // on the floor
      pts.emplace_back(x, 0.0, 0.02 * i + 0.01);  // up the wall
    }
  }
  // Inserted in a shuffled order, as the points of several scans mix in a voxel.
  std::shuffle(pts.begin(), pts.end(), std::mt19937(7));
  return pts;
}

TEST(CorrespondenceTest, PlaneThroughOneScanLineIsRejectedByItsVoxel) {
  VoxelMap map(MapParams());
  map.Insert(ScanLinesAcrossACorner());
  map.Insert(test::PlanePoints(Vector3d(11, 1, 0), Vector3d::UnitX(), Vector3d::UnitY(), 1.0, 4000,
                               0.0, 3));
  const Vector3d near_corner(2.06, 0.03, 0.03);  // beside a line, at the corner
  const Vector3d on_floor(11.1, 1.1, 0.01);      // on a floor patch away from the corner

  PlaneTarget plane;
  CorrespondenceParams params;
  params.plane_max_voxel_angle_deg = 0.0;  // no check
  const CorrespondenceSearch unchecked(map, params);
  ASSERT_TRUE(unchecked.FindPlane(near_corner, &plane));
  EXPECT_GT(std::abs(plane.normal.x()), 0.99);  // the spurious plane across the corner

  params.plane_max_voxel_angle_deg = 10.0;
  const CorrespondenceSearch checked(map, params);
  EXPECT_FALSE(checked.FindPlane(near_corner, &plane));
  ASSERT_TRUE(checked.FindPlane(on_floor, &plane));
  EXPECT_GT(std::abs(plane.normal.z()), 0.99);

  params.plane_max_voxel_angle_deg = 90.0;
  EXPECT_THROW(CorrespondenceSearch(map, params), MappingError);
}

TEST(CorrespondenceTest, FindNearestMatchesBruteForce) {
  VoxelMap map(MapParams());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 3000; ++i) pts.emplace_back(uni(rng), uni(rng), 0.3 * uni(rng));
  map.Insert(pts);
  const std::vector<Vector3d> stored = map.AllPoints();
  const CorrespondenceSearch search(map, CorrespondenceParams());
  for (int t = 0; t < 200; ++t) {
    const Vector3d q(uni(rng), uni(rng), 0.3 * uni(rng));
    const double radius = 0.2 + 0.3 * (t % 4) / 3.0;
    const int k = 1 + t % 16;
    std::vector<double> d2;
    for (const Vector3d& p : stored) {
      if ((p - q).squaredNorm() <= radius * radius) d2.push_back((p - q).squaredNorm());
    }
    std::sort(d2.begin(), d2.end());
    std::array<Vector3d, kMaxPlaneNeighbors> got;
    std::array<double, kMaxPlaneNeighbors> got_d2;
    const int found = search.FindNearest(q, k, radius, &got, &got_d2);
    ASSERT_EQ(found, std::min<int>(k, d2.size()));
    for (int i = 0; i < found; ++i) {
      EXPECT_DOUBLE_EQ(got_d2[i], d2[i]);
      EXPECT_DOUBLE_EQ((got[i] - q).squaredNorm(), got_d2[i]);
    }
  }
  std::array<Vector3d, kMaxPlaneNeighbors> got;
  std::array<double, kMaxPlaneNeighbors> got_d2;
  EXPECT_THROW(search.FindNearest(Vector3d::Zero(), 5, 0.7, &got, &got_d2), MappingError);
}

TEST(CorrespondenceTest, GicpRulesPickTheExpectedVoxel) {
  VoxelMap map(MapParams());
  // Voxel (0,0,0) has too few points for a covariance; (1,0,0) and (-1,0,0) have one each.
  std::vector<Vector3d> pts = {{0.05, 0.25, 0.25}, {0.1, 0.25, 0.3}};
  const std::vector<Vector3d> right = test::PlanePoints(
      Vector3d(0.55, 0.25, 0.25), Vector3d::UnitY(), Vector3d::UnitZ(), 0.2, 10, 0.0, 8);
  const std::vector<Vector3d> left = test::PlanePoints(
      Vector3d(-0.05, 0.25, 0.25), Vector3d::UnitY(), Vector3d::UnitZ(), 0.2, 10, 0.0, 9);
  pts.insert(pts.end(), right.begin(), right.end());
  pts.insert(pts.end(), left.begin(), left.end());
  map.Insert(pts);
  const Vector3d q(0.45, 0.25, 0.25);  // in voxel (0,0,0), nearer the right voxel's mean
  GicpTarget first, nearest;
  ASSERT_TRUE(CorrespondenceSearch(map, CorrespondenceParams()).FindGicpTarget(q, &first));
  EXPECT_EQ(first.voxel->key, (VoxelKey{-1, 0, 0}));  // -x is tried before +x
  CorrespondenceParams p;
  p.gicp_rule = GicpTargetRule::kNearestMean;
  ASSERT_TRUE(CorrespondenceSearch(map, p).FindGicpTarget(q, &nearest));
  EXPECT_EQ(nearest.voxel->key, (VoxelKey{1, 0, 0}));
}

// Flat ground (z = 0) 8-13 m ahead of a sensor 1 m up, seen at grazing incidence along scan
// lines (as a Livox's rosette or a ring LiDAR samples it): 40 lines a scan across the path,
// points 2 cm apart along each, the sensor moving forward 10 cm a scan, each range off by
// Gaussian noise along its beam. Across a line the only spread is that noise, and a plain fit
// of five neighbours leans towards the beams.
struct GroundScans {
  std::vector<std::vector<Vector3d>> points;
  std::vector<Vector3d> origins;
};

GroundScans ScanGroundAlongLines(double range_sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, range_sigma);
  std::uniform_real_distribution<double> line_x(8.0, 13.0);
  GroundScans scans;
  for (int s = 0; s < 10; ++s) {
    const Vector3d origin(0.1 * s, 0.0, 1.0);
    std::vector<Vector3d> pts;
    for (int line = 0; line < 40; ++line) {
      const double x0 = line_x(rng);
      for (double y = -2.0; y <= 2.0; y += 0.02) {
        const Vector3d ray = Vector3d(x0 + 0.3 * std::sin(y), y, 0.0) - origin;
        pts.push_back(origin + (ray.norm() + noise(rng)) * ray.normalized());
      }
    }
    scans.points.push_back(pts);
    scans.origins.push_back(origin);
  }
  return scans;
}

VoxelMap MapOfGroundScans(const GroundScans& scans, bool keep_beams) {
  VoxelMapParams params = MapParams();
  params.min_point_spacing = 0.05;  // as the Avia configs
  params.keep_beams = keep_beams;
  VoxelMap map(params);
  for (std::size_t s = 0; s < scans.points.size(); ++s) {
    map.Insert(scans.points[s], scans.origins[s], RangeTrade::kRefused);
  }
  return map;
}

// Mean tilt of the fitted ground normals (the true one is +z) along x, the beams' direction.
double MeanTiltAlongX(const VoxelMap& map, double range_sigma) {
  CorrespondenceParams params;
  params.range_sigma = range_sigma;
  const CorrespondenceSearch search(map, params);
  double sum = 0.0;
  int n = 0;
  for (double x = 9.0; x <= 12.0; x += 0.05) {
    for (double y = -1.5; y <= 1.5; y += 0.25) {
      PlaneTarget plane;
      if (!search.FindPlane(Vector3d(x, y, 0.0), &plane)) continue;
      sum += plane.normal.z() > 0.0 ? plane.normal.x() : -plane.normal.x();
      ++n;
    }
  }
  EXPECT_GT(n, 500);
  return sum / std::max(n, 1);
}

TEST(CorrespondenceTest, RangeNoiseCorrectionRemovesTheLeanOfFitsAlongScanLines) {
  const VoxelMap map = MapOfGroundScans(ScanGroundAlongLines(0.02, 7), /*keep_beams=*/true);
  const double plain = MeanTiltAlongX(map, 0.0);
  const double corrected = MeanTiltAlongX(map, 0.02);
  // The plain fits lean towards the beams by about two degrees; the corrected ones hardly.
  EXPECT_GT(std::abs(plain), 0.02) << "plain " << plain;
  EXPECT_LT(std::abs(corrected), 0.3 * std::abs(plain))
      << "plain " << plain << " corrected " << corrected;
}

TEST(CorrespondenceTest, RangeNoiseCorrectionNeedsTheBeams) {
  const GroundScans scans = ScanGroundAlongLines(0.03, 8);
  const VoxelMap map = MapOfGroundScans(scans, /*keep_beams=*/false);
  VoxelMapParams params = MapParams();
  params.keep_beams = true;
  VoxelMap no_origin(params);  // beams kept, but none known
  for (const auto& pts : scans.points) no_origin.Insert(pts);
  CorrespondenceParams corrected;
  corrected.range_sigma = 0.03;
  for (const VoxelMap* m : std::array<const VoxelMap*, 2>{&map, &no_origin}) {
    const CorrespondenceSearch plain_search(*m, CorrespondenceParams());
    const CorrespondenceSearch corrected_search(*m, corrected);
    for (double x = 9.0; x <= 12.0; x += 0.25) {
      PlaneTarget a, b;
      const Vector3d q(x, 0.3, 0.0);
      ASSERT_EQ(plain_search.FindPlane(q, &a), corrected_search.FindPlane(q, &b));
      EXPECT_EQ(a.normal, b.normal);  // to the bit: the plain fit stands
      EXPECT_EQ(a.offset, b.offset);
    }
  }
  CorrespondenceParams bad;
  bad.range_sigma = -0.01;
  EXPECT_THROW(CorrespondenceSearch(map, bad), MappingError);
  bad.range_sigma = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CorrespondenceSearch(map, bad), MappingError);
}

// A wall 10 m ahead, seen within 30 deg of head-on by a sensor moving along it, sampled at
// random with range noise along the beams: the fitted normals spread across the wall's as
// PlaneTarget::normal_noise predicts (0.12 against 0.10 rad^2 here: five neighbours a few
// centimetres apart, each 2 cm off), and without the noise's figure nothing is predicted.
TEST(CorrespondenceTest, NormalNoiseIsTheSpreadOfTheFittedNormals) {
  const double sigma = 0.02;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> along(-3.0, 3.0), up(-1.0, 1.0), depth(6.0, 10.0);
  VoxelMapParams params = MapParams();
  params.keep_beams = true;
  VoxelMap map(params);
  for (int s = 0; s < 10; ++s) {
    const Vector3d origin(0.0, 0.1 * s, 0.0);
    std::vector<Vector3d> pts;
    for (int i = 0; i < 400; ++i) {
      const Vector3d ray = Vector3d(depth(rng), along(rng), up(rng)) - origin;
      const Vector3d on_wall = origin + ray * (10.0 - origin.x()) / ray.x();
      const Vector3d beam = (on_wall - origin).normalized();
      pts.push_back(on_wall + noise(rng) * beam);
    }
    map.Insert(pts, origin, RangeTrade::kRefused);
  }
  CorrespondenceParams corrected;
  corrected.range_sigma = sigma;
  const CorrespondenceSearch search(map, corrected);
  const CorrespondenceSearch blind(map, CorrespondenceParams());
  double spread = 0.0, predicted = 0.0;
  int n = 0;
  for (double y = -2.0; y <= 2.0; y += 0.1) {
    for (double z = -0.8; z <= 0.8; z += 0.1) {
      PlaneTarget plane, plain;
      if (!search.FindPlane(Vector3d(10.0, y, z), &plane)) continue;
      ASSERT_TRUE(blind.FindPlane(Vector3d(10.0, y, z), &plain));
      EXPECT_TRUE(plain.normal_noise.isZero(0.0));
      spread += plane.normal.y() * plane.normal.y() + plane.normal.z() * plane.normal.z();
      predicted += plane.normal_noise.trace();
      ++n;
    }
  }
  ASSERT_GT(n, 500);
  EXPECT_GT(spread / predicted, 0.5) << spread / n << " against " << predicted / n;
  EXPECT_LT(spread / predicted, 2.0) << spread / n << " against " << predicted / n;
}

}  // namespace
}  // namespace ealio::mapping
