// SlidingWindowEstimator::RegisterAt: the LiDAR alone, a scan against a map from a guess.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "core/preintegration.h"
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

// SolveScan then Marginalize is AddScan in two steps (the odometry runs the second beside the
// map update): scans in a room, registered with the LiDAR and summarised into the window,
// give the same states to the bit either way.
TEST(SolveScan, ThenMarginalizeIsAddScan) {
  const OdometryParams params = ParamsFor(Mode::kFull);
  const ScanPreparation prep(params.preprocess, params.normals, Eigen::Isometry3d::Identity());
  const auto room = mapping::test::RoomPoints(Eigen::Vector3d(8, 6, 3), 400.0, 5);
  mapping::VoxelMap map(params.map);
  map.Insert(room);
  const Eigen::Vector3d f(0.0, 0.0, params.imu.gravity);  // at rest
  SlidingWindowEstimator whole(params), split(params);
  NavState start;
  start.p_world_imu = Eigen::Vector3d(4.0, 3.0, 1.5);
  whole.Initialize(start);
  split.Initialize(start);
  for (int k = 1; k <= 3; ++k) {
    Eigen::Isometry3d seen = Eigen::Isometry3d::Identity();
    seen.translation() = start.p_world_imu + Eigen::Vector3d(0.01 * k, 0.0, 0.0);
    const PreparedScan scan = prep.Prepare(0.1 * k, SeenFrom(room, seen), true);
    const NavState latest = whole.Latest();
    Preintegration pre(latest.bias_acc, latest.bias_gyro, params.imu);
    for (int i = 0; i < 20; ++i) pre.IntegrateMeasurement(0.005, f, Eigen::Vector3d::Zero());
    NavState predicted = latest;
    predicted.time = 0.1 * k;
    const SolveReport a = whole.AddScan(pre, predicted, scan.body, map);
    const SolveReport b = split.SolveScan(pre, predicted, scan.body, map);
    EXPECT_GE(split.Marginalize(), 0.0);
    ASSERT_TRUE(a.lidar_used);
    ASSERT_TRUE(b.lidar_used);
    const NavState x = whole.Latest(), y = split.Latest();
    EXPECT_EQ(x.p_world_imu, y.p_world_imu) << "scan " << k;
    EXPECT_EQ(x.q_world_imu.coeffs(), y.q_world_imu.coeffs()) << "scan " << k;
    EXPECT_EQ(x.v_world, y.v_world) << "scan " << k;
    EXPECT_EQ(x.bias_acc, y.bias_acc) << "scan " << k;
  }
}

}  // namespace
}  // namespace ealio::lio
