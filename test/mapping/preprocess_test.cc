#include "mapping/preprocess.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "mapping/mapping_error.h"
#include "test/mapping/scenes.h"

namespace ealio::mapping {
namespace {

using Eigen::Vector3d;

TEST(PreprocessTest, DownsamplesToCellCentroidsInKeyOrder) {
  PreprocessParams params;
  params.min_range = 0.0;
  const std::vector<Vector3d> pts = {
      {1.1, 1.1, 1.1}, {1.3, 1.2, 1.4}, {2.6, 1.1, 1.1}, {1.2, 1.2, 1.3}, {-1.2, 1.1, 1.1}};
  const PreprocessedScan out = Preprocess(pts, params);
  ASSERT_EQ(out.points.size(), 3u);
  EXPECT_EQ(out.stats.downsampled, 3);
  // Keys (-3,2,2) < (2,2,2) < (5,2,2).
  EXPECT_TRUE(out.points[0].isApprox(Vector3d(-1.2, 1.1, 1.1), 1e-12));
  EXPECT_TRUE(out.points[1].isApprox(Vector3d(3.6 / 3, 3.5 / 3, 3.8 / 3), 1e-12));
  EXPECT_TRUE(out.points[2].isApprox(Vector3d(2.6, 1.1, 1.1), 1e-12));
}

TEST(PreprocessTest, IsDeterministicAndIndependentOfPointOrder) {
  std::vector<Vector3d> pts = test::RoomPoints(Vector3d(6, 5, 3), 40.0, 1);
  for (Vector3d& p : pts) p -= Vector3d(3, 2.5, 1.5);  // sensor in the middle
  const PreprocessedScan a = Preprocess(pts);
  const PreprocessedScan b = Preprocess(pts);
  std::mt19937 rng(2);
  std::shuffle(pts.begin(), pts.end(), rng);
  const PreprocessedScan c = Preprocess(pts);
  ASSERT_EQ(a.points.size(), c.points.size());
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.covariances, b.covariances);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_LT((a.points[i] - c.points[i]).norm(), 1e-12);
    EXPECT_EQ(a.has_covariance[i], c.has_covariance[i]);
  }
}

TEST(PreprocessTest, DropsNonFiniteBlindAndFarPoints) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PreprocessParams params;
  params.min_range = 1.0;
  params.max_range = 10.0;
  const std::vector<Vector3d> pts = {{nan, 0, 0},
                                     {0.2, 0.1, 0},
                                     {5.0, 0.0, 0},
                                     {20.0, 0.0, 0},
                                     {0, 0, -std::numeric_limits<double>::infinity()},
                                     {0, 3, 0}};
  const PreprocessedScan out = Preprocess(pts, params);
  EXPECT_EQ(out.stats.input, 6);
  EXPECT_EQ(out.stats.non_finite, 2);
  EXPECT_EQ(out.stats.out_of_range, 2);
  EXPECT_EQ(out.stats.filtered, 2);
  ASSERT_EQ(out.filtered.size(), 2u);
  EXPECT_EQ(out.filtered[0], Vector3d(5, 0, 0));
  for (const Vector3d& p : out.points) EXPECT_TRUE(p.allFinite());
}

TEST(PreprocessTest, SurfaceCovarianceFromNeighbouringCentroids) {
  // A wall x = 5 with 2 cm noise, and one isolated point.
  std::vector<Vector3d> pts = test::PlanePoints(Vector3d(5, 0, 0), Vector3d::UnitY(),
                                                Vector3d::UnitZ(), 3.0, 6000, 0.01, 3);
  pts.push_back(Vector3d(-8.0, -8.0, 2.0));
  const PreprocessedScan out = Preprocess(pts);
  ASSERT_EQ(out.has_covariance.size(), out.points.size());
  int planar = 0;
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    if (out.points[i].x() < 0.0) {
      EXPECT_FALSE(out.has_covariance[i]) << "isolated point";
      EXPECT_EQ(out.regularized_covariances[i], Eigen::Matrix3d::Identity());
      continue;
    }
    if (!out.has_covariance[i]) continue;
    ++planar;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(out.covariances[i]);
    EXPECT_GT(std::abs(es.eigenvectors().col(0).x()), 0.99);
    // Regularised: 1e-3 along the normal x.
    EXPECT_NEAR(out.regularized_covariances[i](0, 0), 1e-3, 2e-3);
  }
  EXPECT_EQ(planar, out.stats.with_covariance);
  EXPECT_GT(planar, static_cast<int>(0.9 * (out.points.size() - 1)));
}

TEST(PreprocessTest, CovarianceCanBeSwitchedOff) {
  PreprocessParams params;
  params.estimate_covariance = false;
  const PreprocessedScan out = Preprocess(test::RoomPoints(Vector3d(4, 4, 3), 20.0, 4), params);
  EXPECT_GT(out.points.size(), 0u);
  EXPECT_EQ(out.stats.with_covariance, 0);
}

TEST(PreprocessTest, RejectsBadParams) {
  const std::vector<Vector3d> pts = {{1, 1, 1}};
  PreprocessParams p;
  p.voxel_size = -1.0;
  EXPECT_THROW(Preprocess(pts, p), MappingError);
  p = PreprocessParams();
  p.max_range = 0.1;  // below min_range
  EXPECT_THROW(Preprocess(pts, p), MappingError);
  p = PreprocessParams();
  p.min_neighbors = 1;
  EXPECT_THROW(Preprocess(pts, p), MappingError);
  EXPECT_NO_THROW(Preprocess({}, PreprocessParams()));
}

// VoxelCentroids is Preprocess's downsampling alone: the same centroids, bit for bit, of a
// cloud the range filter keeps whole; non-finite points are left out, a bad size throws.
TEST(PreprocessTest, VoxelCentroidsArePreprocessCentroids) {
  std::vector<Vector3d> cloud = test::CornerPoints(6.0, 5000, 4);
  PreprocessParams params;
  params.min_range = 0.0;
  params.voxel_size = 0.2;
  params.estimate_covariance = false;
  EXPECT_EQ(VoxelCentroids(cloud, 0.2), Preprocess(cloud, params).points);
  cloud.push_back(Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(VoxelCentroids(cloud, 0.2), Preprocess(cloud, params).points);
  EXPECT_THROW(VoxelCentroids(cloud, 0.0), MappingError);
  EXPECT_THROW(VoxelCentroids(cloud, std::numeric_limits<double>::infinity()), MappingError);
}

TEST(PreprocessTest, ScanPointsConvertsInOrder) {
  LidarScan scan;
  scan.points.resize(2);
  scan.points[0].p_lidar = Eigen::Vector3f(1.5f, 2.0f, -3.0f);
  scan.points[1].p_lidar = Eigen::Vector3f(0.0f, 0.25f, 4.0f);
  const std::vector<Vector3d> pts = ScanPoints(scan);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0], Vector3d(1.5, 2.0, -3.0));
  EXPECT_EQ(pts[1], Vector3d(0.0, 0.25, 4.0));
}

// Two laser lines fired in turn (as a spinning LiDAR's rings are interleaved in its cloud),
// each sweeping `n` beams 0.2 deg apart over a wall 20 m ahead, every `dt` s; `range(line, k)`
// gives each beam's range (the wall alone: 20 m over the cosine of the azimuth).
template <typename Range>
LidarScan TwoLines(int n, Range range, double dt = 5.5e-5) {
  LidarScan scan;
  for (int k = 0; k < n; ++k) {
    for (int line = 0; line < 2; ++line) {
      const double az = (k - n / 2) * 0.2 * M_PI / 180.0;
      const double el = (line == 0 ? -1.0 : 1.0) * M_PI / 180.0;
      const double r = range(line, k);
      LidarPoint p;
      p.p_lidar =
          (r * Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)))
              .cast<float>();
      p.time = k * dt;
      p.line = static_cast<std::uint8_t>(line);
      scan.points.push_back(p);
    }
  }
  return scan;
}

double WallRange(int k, int n) { return 20.0 / std::cos((k - n / 2) * 0.2 * M_PI / 180.0); }

TEST(RoughAlongLines, AWallWithTheSensorsNoiseIsSmooth) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.03);  // a VLP-16's range noise
  const int n = 200;
  const LidarScan scan = TwoLines(n, [&](int, int k) { return WallRange(k, n) + noise(rng); });
  const std::vector<std::uint8_t> rough = RoughAlongLines(scan, 0.3);
  ASSERT_EQ(rough.size(), scan.points.size());
  // 0.3 m is four standard deviations of the noise's second difference (0.073 m); each line's
  // two ends, with one neighbour, are judged on the first difference.
  EXPECT_EQ(std::count(rough.begin(), rough.end(), 1), 0);
}

TEST(RoughAlongLines, FoliageDepthsAreRough) {
  // Each beam meets a leaf at its own depth inside a crown (exponential, 1 m mean free path).
  std::mt19937 rng(4);
  std::exponential_distribution<double> depth(1.0);
  const int n = 200;
  const LidarScan scan =
      TwoLines(n, [&](int line, int k) { return line == 1 ? 15.0 + depth(rng) : WallRange(k, n); });
  const std::vector<std::uint8_t> rough = RoughAlongLines(scan, 0.3);
  int crown = 0, wall = 0;
  for (std::size_t i = 0; i < rough.size(); ++i) {
    (scan.points[i].line == 1 ? crown : wall) += rough[i];
  }
  EXPECT_GT(crown, 0.8 * n);  // the crown's line: most beams
  EXPECT_EQ(wall, 0);         // the wall's line, interleaved with it, untouched
}

TEST(RoughAlongLines, ASpikeMarksItselfAndItsTwoNeighboursOnly) {
  const int n = 50;
  const LidarScan scan = TwoLines(
      n, [&](int line, int k) { return WallRange(k, n) + (line == 0 && k == 20 ? 1.0 : 0.0); });
  const std::vector<std::uint8_t> rough = RoughAlongLines(scan, 0.3);
  for (int k = 0; k < n; ++k) {
    // Beam k of line 0 is point 2k: the spike jumps, and so do the beams either side of it,
    // whose second differences it enters (by half its height).
    const bool expected = k >= 19 && k <= 21;
    EXPECT_EQ(rough[2 * k], expected ? 1 : 0) << "beam " << k;
    EXPECT_EQ(rough[2 * k + 1], 0) << "beam " << k;
  }
}

TEST(RoughAlongLines, ReturnsAloneOnTheirLineAreRough) {
  const int n = 60;
  // Line 1 returns only every tenth beam (a far, dark surface): no neighbour near in time.
  LidarScan scan = TwoLines(n, [&](int, int k) { return WallRange(k, n); });
  LidarScan sparse;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    if (scan.points[i].line == 0 || (i / 2) % 10 == 0) sparse.points.push_back(scan.points[i]);
  }
  const std::vector<std::uint8_t> rough = RoughAlongLines(sparse, 0.3);
  for (std::size_t i = 0; i < sparse.points.size(); ++i) {
    EXPECT_EQ(rough[i], sparse.points[i].line == 1 ? 1 : 0) << "point " << i;
  }
  EXPECT_TRUE(RoughAlongLines(LidarScan(), 0.3).empty());
}

}  // namespace
}  // namespace ealio::mapping
