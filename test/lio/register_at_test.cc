// SlidingWindowEstimator::RegisterAt: the LiDAR alone, a scan against a map from a guess.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "core/so3.h"
#include "lio/scan_preparation.h"
#include "lio/sliding_window.h"
#include "mapping/voxel_map.h"
#include "test/mapping/scenes.h"

namespace ealio::lio {
namespace {

using mapping::test::SeenFrom;

OdometryParams ParamsFor(Mode mode) {
  OdometryParams params;
  ApplyMode(mode, &params);
  return params;
}

// From the identity to a pose 0.25 m and 3 deg away, inside a closed room, in every mode.
TEST(RegisterAt, RecoversTheScansPoseInARoom) {
  const auto room = mapping::test::RoomPoints(Eigen::Vector3d(8, 6, 3), 400.0, 5);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = so3::Exp(Eigen::Vector3d(0.01, -0.02, 0.05));
  truth.translation() = Eigen::Vector3d(4.2, 2.9, 1.4);
  for (Mode mode : {Mode::kBaseline, Mode::kAngle, Mode::kFull}) {
    const OdometryParams params = ParamsFor(mode);
    const ScanPreparation prep(params.preprocess, params.normals, Eigen::Isometry3d::Identity());
    mapping::VoxelMap map(params.map);
    map.Insert(room);
    const PreparedScan scan =
        prep.Prepare(0.0, SeenFrom(room, truth), /*with_normals=*/mode != Mode::kBaseline);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(4.0, 3.0, 1.5);
    const SolveReport report = SlidingWindowEstimator(params).RegisterAt(scan.body, map, 10, &T);
    ASSERT_TRUE(report.lidar_used) << ToString(mode);
    EXPECT_TRUE(report.solver_ok);
    EXPECT_GT(report.iterations, 0);
    EXPECT_LT((T.translation() - truth.translation()).norm(), 0.01) << ToString(mode);
    // 0.14 deg is left: the 0.5 m centroids of the cells that the room's edges and corners cut
    // lie off the walls' planes, in a room of 8 m (one of 24 m leaves 0.006 deg).
    EXPECT_LT(so3::Log(Eigen::Matrix3d(truth.linear().transpose() * T.linear())).norm(), 5e-3);
    // The Hessian of the result: a closed room constrains every direction.
    const Eigen::Matrix3d H_tt = report.hessian.hessian.topLeftCorner<3, 3>();
    EXPECT_GT(H_tt.eigenvalues().real().minCoeff(), 0.0);
  }
}

// An empty map, or too few matches, leaves the guess as it was.
TEST(RegisterAt, WithoutEnoughMatchesTheGuessStays) {
  const OdometryParams params = ParamsFor(Mode::kFull);
  const ScanPreparation prep(params.preprocess, params.normals, Eigen::Isometry3d::Identity());
  const auto room = mapping::test::RoomPoints(Eigen::Vector3d(8, 6, 3), 400.0, 6);
  const PreparedScan scan = prep.Prepare(0.0, room, true);
  const SlidingWindowEstimator estimator(params);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1, 2, 3);
  mapping::VoxelMap empty(params.map);
  EXPECT_FALSE(estimator.RegisterAt(scan.body, empty, 10, &T).lidar_used);
  mapping::VoxelMap far(params.map);
  far.Insert(mapping::test::RoomPoints(Eigen::Vector3d(2, 2, 2), 50.0, 7));  // elsewhere
  T.translation() = Eigen::Vector3d(100, 0, 0);
  EXPECT_FALSE(estimator.RegisterAt(scan.body, far, 10, &T).lidar_used);
  EXPECT_EQ(T.translation(), Eigen::Vector3d(100, 0, 0));
}

}  // namespace
}  // namespace ealio::lio
