// The accelerometer bias hold of the estimator (imu_trust.bias_hold_sigma,
// factors/bias_hold_factor.h): a platform at rest whose accelerometer reads a bias of
// 0.1 m/s^2 along x. The zero-velocity factors make that bias observable, as a LiDAR's
// weak residuals make a bias "observable" along a direction they do not really see: free,
// the estimate absorbs it; held along x, it stays where it was.
#include <vector>

#include <gtest/gtest.h>

#include "core/preintegration.h"
#include "lio/sliding_window.h"
#include "mapping/voxel_map.h"

namespace ealio::lio {
namespace {

constexpr double kScan = 0.1;  // s

OdometryParams StillStartParams() {
  OdometryParams p;
  p.estimator.estimate_gravity = false;
  p.estimator.init_attitude_sigma = 1e-5;  // the tilt cannot stand in for the bias
  p.imu_trust.bias_hold_sigma = 1e-4;
  return p;
}

// The accelerometer bias after `scans` still scans, holding the bias along `hold` (body frame)
// on each, or along nothing.
Eigen::Vector3d BiasAfterStillScans(const std::vector<Eigen::Vector3d>& hold, int scans) {
  const OdometryParams params = StillStartParams();
  SlidingWindowEstimator estimator(params);
  estimator.Initialize(NavState{});
  const mapping::VoxelMap empty_map;
  const Eigen::Vector3d f(0.1, 0.0, params.imu.gravity);  // at rest, with the bias
  for (int k = 1; k <= scans; ++k) {
    const NavState latest = estimator.Latest();
    Preintegration pre(latest.bias_acc, latest.bias_gyro, params.imu);
    for (int i = 0; i < 20; ++i) pre.IntegrateMeasurement(kScan / 20, f, Eigen::Vector3d::Zero());
    NavState predicted = latest;
    predicted.time = k * kScan;
    BodyScan scan;
    scan.time = predicted.time;
    estimator.AddScan(pre, predicted, scan, empty_map, /*still=*/true, /*use_lidar=*/false, hold);
  }
  return estimator.Latest().bias_acc;
}

TEST(BiasHold, WithoutItTheStillScansTeachTheBias) {
  EXPECT_NEAR(BiasAfterStillScans({}, 30).x(), 0.1, 0.02);
}

TEST(BiasHold, HeldAlongTheDirectionTheBiasStays) {
  EXPECT_NEAR(BiasAfterStillScans({Eigen::Vector3d::UnitX()}, 30).x(), 0.0, 0.01);
}

TEST(BiasHold, HeldAlongAnotherDirectionTheBiasIsStillLearned) {
  const Eigen::Vector3d b = BiasAfterStillScans({Eigen::Vector3d::UnitY()}, 30);
  EXPECT_NEAR(b.x(), 0.1, 0.02);
  EXPECT_NEAR(b.y(), 0.0, 1e-3);
}

}  // namespace
}  // namespace ealio::lio
