// The shared building blocks: voxel keys, covariance shape, and the scan grid.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "mapping/covariance.h"
#include "mapping/mapping_error.h"
#include "mapping/point_grid.h"
#include "mapping/voxel_key.h"

namespace ealio::mapping {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

TEST(VoxelKeyTest, FloorsAndRejectsUnrepresentablePoints) {
  VoxelKey k;
  ASSERT_TRUE(KeyOf(Vector3d(0.49, -0.01, 1.0), 2.0, &k));
  EXPECT_EQ(k, (VoxelKey{0, -1, 2}));
  EXPECT_FALSE(KeyOf(Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0), 2.0, &k));
  EXPECT_FALSE(KeyOf(Vector3d(0, std::numeric_limits<double>::infinity(), 0), 2.0, &k));
  EXPECT_FALSE(KeyOf(Vector3d(0, 0, 1e12), 2.0, &k));
  EXPECT_NE(HashKey({1, 2, 3}), HashKey({3, 2, 1}));
  EXPECT_TRUE(VoxelCenter({0, -1, 2}, 0.5).isApprox(Vector3d(0.25, -0.25, 1.25)));
}

TEST(CovarianceTest, ShapeOfPlaneLineAndBlob) {
  const SurfaceShape plane = AnalyzeCovariance(Vector3d(1.0, 0.0, 1.0).asDiagonal());
  EXPECT_NEAR(std::abs(plane.normal.y()), 1.0, 1e-12);
  EXPECT_NEAR(plane.planarity, 1.0, 1e-12);
  const SurfaceShape line = AnalyzeCovariance(Vector3d(0.0, 0.0, 1.0).asDiagonal());
  EXPECT_NEAR(line.planarity, 0.0, 1e-12);
  const SurfaceShape blob = AnalyzeCovariance(Matrix3d::Identity());
  EXPECT_NEAR(blob.planarity, 0.0, 1e-12);
  EXPECT_EQ(AnalyzeCovariance(Matrix3d::Zero()).planarity, 0.0);
  EXPECT_NEAR(Planarity(Vector3d(0.1, 0.5, 1.0)), 0.8, 1e-12);
  EXPECT_NEAR(Planarity(Vector3d(0.0, 0.01, 1.0)), 1.0, 1e-12);  // a thin strip is planar
}

TEST(CovarianceTest, FastAndAccurateSolversAgree) {
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int t = 0; t < 50; ++t) {
    Matrix3d a;
    for (int i = 0; i < 9; ++i) a(i) = g(rng);
    const Matrix3d c = a * Vector3d(1.0, 0.5, 1e-3).asDiagonal() * a.transpose();
    const SurfaceShape s1 = AnalyzeCovariance(c, false);
    const SurfaceShape s2 = AnalyzeCovariance(c, true);
    EXPECT_GT(std::abs(s1.normal.dot(s2.normal)), 1.0 - 1e-9);
    EXPECT_NEAR(s1.planarity, s2.planarity, 1e-9);
  }
}

TEST(CovarianceTest, RegularisationKeepsEigenvectorsAndReplacesEigenvalues) {
  const Matrix3d rot = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Matrix3d c = rot * Vector3d(0.04, 0.01, 1e-5).asDiagonal() * rot.transpose();
  const SurfaceShape s = AnalyzeCovariance(c);
  EXPECT_GT(std::abs(s.normal.dot(rot.col(2))), 1.0 - 1e-9);
  const Matrix3d r = RegularizeCovariance(s, Vector3d(1e-3, 1.0, 1.0));
  EXPECT_NEAR(rot.col(2).dot(r * rot.col(2)), 1e-3, 1e-9);
  EXPECT_NEAR(rot.col(0).dot(r * rot.col(0)), 1.0, 1e-9);
  EXPECT_NEAR(rot.col(1).dot(r * rot.col(0)), 0.0, 1e-9);
  EXPECT_LT((r - r.transpose()).norm(), 1e-12);
}

TEST(MomentSumsTest, MatchesTwoPassMeanAndCovarianceFarFromTheOrigin) {
  const Vector3d far(1e5, -2e5, 30.0);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 100; ++i) pts.push_back(far + Vector3d(uni(rng), 0.1 * uni(rng), uni(rng)));
  MomentSums sums(pts[0]);
  for (const Vector3d& p : pts) sums.Add(p);
  Vector3d mean = Vector3d::Zero();
  for (const Vector3d& p : pts) mean += p - far;
  mean = far + mean / pts.size();
  Matrix3d cov = Matrix3d::Zero();
  for (const Vector3d& p : pts) cov += (p - mean) * (p - mean).transpose();
  cov /= pts.size();
  EXPECT_EQ(sums.count(), 100);
  EXPECT_LT((sums.Mean() - mean).norm(), 1e-9);
  EXPECT_LT((sums.Covariance() - cov).norm(), 1e-9);
}

// The six distinct second moments give the covariance of the full outer products to the bit
// (the products commute), and it is exactly symmetric.
TEST(MomentSumsTest, SixMomentsGiveTheOuterProductCovarianceBitForBit) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> uni(-3.0, 3.0);
  const Vector3d anchor(12.3, -4.5, 0.7);
  MomentSums sums(anchor);
  Vector3d sum = Vector3d::Zero();
  Matrix3d sum_sq = Matrix3d::Zero();
  for (int i = 0; i < 57; ++i) {
    const Vector3d p = anchor + Vector3d(uni(rng), uni(rng), 0.01 * uni(rng));
    sums.Add(p);
    const Vector3d d = p - anchor;
    sum += d;
    sum_sq += d * d.transpose();
  }
  const Vector3d m = sum / 57;
  const Matrix3d want = sum_sq / 57 - m * m.transpose();
  const Matrix3d got = sums.Covariance();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(got(r, c), want(r, c)) << r << c;
      EXPECT_EQ(got(r, c), got(c, r)) << r << c;
    }
  }
  EXPECT_EQ(sums.Mean(), Vector3d(anchor + sum / 57));
}

// Checks the grid's invariants over `pts`: every cell found by its key, cells in strictly
// ascending key order, each point in the cell of its key. Returns the points held.
int ExpectConsistentCells(const PointGrid& grid, const std::vector<Vector3d>& pts) {
  int total = 0;
  for (int c = 0; c < grid.num_cells(); ++c) {
    total += grid.cell_count(c);
    EXPECT_EQ(grid.FindCell(grid.cell_key(c)), c);
    if (c > 0) {
      EXPECT_TRUE(grid.cell_key(c - 1) < grid.cell_key(c)) << c;
    }
    for (const std::int32_t* it = grid.cell_begin(c); it != grid.cell_end(c); ++it) {
      VoxelKey k;
      EXPECT_TRUE(grid.KeyOfPoint(pts[*it], &k));
      EXPECT_EQ(k, grid.cell_key(c));
    }
  }
  return total;
}

TEST(PointGridTest, NeighbourhoodHoldsEveryPointWithinOneCell) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-3.0, 3.0);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 2000; ++i) pts.emplace_back(uni(rng), uni(rng), uni(rng));
  pts.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  const PointGrid grid(pts, 0.7);
  EXPECT_EQ(ExpectConsistentCells(grid, pts), 2000);  // the NaN point is in no cell
  EXPECT_EQ(grid.FindCell({1000, 0, 0}), -1);
  for (int t = 0; t < 50; ++t) {
    const Vector3d q(uni(rng), uni(rng), uni(rng));
    std::vector<int> seen;
    grid.ForEachNeighbor(q, [&seen](std::int32_t j) { seen.push_back(j); });
    std::vector<int> cube;
    grid.ForEachInCube(q, 0.5, [&cube](std::int32_t j) { cube.push_back(j); });
    for (int j = 0; j < 2000; ++j) {
      if ((pts[j] - q).norm() <= 0.7) {
        EXPECT_NE(std::find(seen.begin(), seen.end(), j), seen.end()) << j;
      }
      if ((pts[j] - q).cwiseAbs().maxCoeff() <= 0.5) {
        EXPECT_NE(std::find(cube.begin(), cube.end(), j), cube.end()) << j;
      }
    }
    EXPECT_LE(cube.size(), seen.size());
  }
  EXPECT_THROW(PointGrid(pts, 0.0), MappingError);
}

// Keys spanning more than 2^21 cells along an axis cannot be packed for the sort: the grid
// falls back to comparing keys and must still hold its cells in key order.
// Both sorts (comparison for few cells, radix passes for many) and the fallback for extents
// beyond 63 packed bits order the cells alike.
TEST(PointGridTest, CellsAreInKeyOrderOverAnyExtent) {
  for (const double far : {10.0, 1e4, 1e7}) {
    for (const int n : {500, 3000}) {
      std::vector<Vector3d> pts;
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> uni(-far, far);
      for (int i = 0; i < n; ++i) pts.emplace_back(uni(rng), uni(rng) * 1e-3, uni(rng));
      const PointGrid grid(pts, 1.0);
      SCOPED_TRACE(std::to_string(far) + " " + std::to_string(n));
      EXPECT_EQ(ExpectConsistentCells(grid, pts), n);
    }
  }
}

// The neighbour cells come in key order, whichever cells of a column are empty or lie below
// or above the block (one look-up finds a column; its cells outside the block are skipped).
TEST(PointGridTest, NeighbourCellsAreEveryOccupiedCellOfTheBlockInKeyOrder) {
  std::vector<Vector3d> pts;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> cell(-3, 3);
  for (int i = 0; i < 120; ++i) {
    pts.emplace_back(cell(rng) + 0.5, cell(rng) + 0.5, cell(rng) + 0.5);
  }
  const PointGrid grid(pts, 1.0);
  for (int x = -3; x <= 3; ++x) {
    for (int y = -3; y <= 3; ++y) {
      for (int z = -3; z <= 3; ++z) {
        std::vector<int> got;
        grid.ForEachNeighborCell(Vector3d(x + 0.5, y + 0.5, z + 0.5),
                                 [&got](int c) { got.push_back(c); });
        std::vector<int> want;
        for (int c = 0; c < grid.num_cells(); ++c) {
          const VoxelKey& k = grid.cell_key(c);
          if (std::abs(k.x - x) <= 1 && std::abs(k.y - y) <= 1 && std::abs(k.z - z) <= 1) {
            want.push_back(c);
          }
        }
        EXPECT_EQ(got, want) << x << " " << y << " " << z;
      }
    }
  }
}

}  // namespace
}  // namespace ealio::mapping
