#include "lio/scan_preparation.h"

#include <vector>

#include <gtest/gtest.h>

#include "test/mapping/scenes.h"

namespace ealio::lio {
namespace {

// The LiDAR's extrinsic only moves the results into the IMU frame: the points by the whole
// transform, the covariances and normals by its rotation. With the identity rotation (the
// Avia and its built-in IMU) they are the LiDAR-frame numbers themselves.
TEST(ScanPreparationTest, ExtrinsicMovesPointsCovariancesAndNormals) {
  const std::vector<Eigen::Vector3d> cloud = mapping::test::CornerPoints(6.0, 8000, 2);
  const mapping::PreprocessParams pre;
  const mapping::NormalParams normals;
  const PreparedScan lidar =
      ScanPreparation(pre, normals, Eigen::Isometry3d::Identity()).Prepare(1.0, cloud, true);
  ASSERT_GT(lidar.stable_normals, 50);

  Eigen::Isometry3d shifted = Eigen::Isometry3d::Identity();
  shifted.translation() = Eigen::Vector3d(0.04, 0.02, -0.03);
  Eigen::Isometry3d turned = shifted;
  turned.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -2, 3).normalized()).matrix();
  for (const Eigen::Isometry3d& T : {shifted, turned}) {
    const PreparedScan body = ScanPreparation(pre, normals, T).Prepare(1.0, cloud, true);
    const Eigen::Matrix3d R = T.linear();
    ASSERT_EQ(body.body.points.size(), lidar.body.points.size());
    EXPECT_EQ(body.stable_normals, lidar.stable_normals);
    EXPECT_EQ(body.body.sensor_origin, T.translation());
    for (size_t i = 0; i < lidar.body.points.size(); ++i) {
      EXPECT_LT((body.body.points[i] - T * lidar.body.points[i]).norm(), 1e-12);
      EXPECT_LT((body.body.covariances[i] - R * lidar.body.covariances[i] * R.transpose())
                    .cwiseAbs()
                    .maxCoeff(),
                1e-12);
      EXPECT_LT((body.body.normals[i] - R * lidar.body.normals[i]).norm(), 1e-12);
      EXPECT_EQ(body.body.stable_normal[i], lidar.body.stable_normal[i]);
    }
  }
}

// The preparation shares its grids, covariances and normals among a pool's threads (the
// normals' cloud and grid are built beside the downsampling): the same bits for any thread
// count.
TEST(ScanPreparationTest, ThreadCountChangesNoBit) {
  const std::vector<Eigen::Vector3d> cloud = mapping::test::CornerPoints(6.0, 8000, 2);
  const mapping::PreprocessParams pre;
  const mapping::NormalParams normals;
  const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const PreparedScan alone = ScanPreparation(pre, normals, T).Prepare(1.0, cloud, true);
  ASSERT_GT(alone.stable_normals, 50);
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    const PreparedScan shared = ScanPreparation(pre, normals, T, &pool).Prepare(1.0, cloud, true);
    EXPECT_EQ(shared.body.points, alone.body.points) << threads;
    EXPECT_EQ(shared.body.covariances, alone.body.covariances) << threads;
    EXPECT_EQ(shared.body.has_covariance, alone.body.has_covariance) << threads;
    EXPECT_EQ(shared.body.normals, alone.body.normals) << threads;
    EXPECT_EQ(shared.body.stable_normal, alone.body.stable_normal) << threads;
    EXPECT_EQ(shared.map_points, alone.map_points) << threads;
  }
}

// preprocess.point_stride: points 0, k, 2k, ... with their own times; the scan's span kept.
TEST(ScanPreparationTest, ThinScanKeepsEveryKthPoint) {
  LidarScan scan;
  scan.time_begin = 10.0;
  scan.time_end = 10.1;
  for (int i = 0; i < 10; ++i) {
    LidarPoint p;
    p.p_lidar = Eigen::Vector3f(static_cast<float>(i), 0.0f, 0.0f);
    p.time = 10.0 + 0.01 * i;
    scan.points.push_back(p);
  }
  const LidarScan third = ThinScan(scan, 3);
  ASSERT_EQ(third.points.size(), 4u);  // 0, 3, 6, 9
  for (size_t j = 0; j < third.points.size(); ++j) {
    EXPECT_EQ(third.points[j].p_lidar.x(), 3.0f * j);
    EXPECT_EQ(third.points[j].time, scan.points[3 * j].time);
  }
  EXPECT_EQ(third.time_begin, 10.0);
  EXPECT_EQ(third.time_end, 10.1);
  EXPECT_EQ(ThinScan(scan, 1).points.size(), 10u);
  EXPECT_EQ(ThinScan(scan, 0).points.size(), 10u);  // below 1 means 1
}

}  // namespace
}  // namespace ealio::lio
