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

}  // namespace
}  // namespace ealio::lio
