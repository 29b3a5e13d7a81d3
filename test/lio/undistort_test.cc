#include "lio/undistort.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/so3.h"

namespace ealio::lio {
namespace {

constexpr double kG = 9.80665;

// A platform spinning in place about z at `rate` rad/s, with an exact IMU at 400 Hz.
std::vector<ImuSample> SpinningImu(double rate, double duration) {
  std::vector<ImuSample> out;
  for (int k = 0; k <= static_cast<int>(duration * 400.0) + 1; ++k) {
    out.push_back({k / 400.0, Eigen::Vector3d(0, 0, kG), Eigen::Vector3d(0, 0, rate)});
  }
  return out;
}

// A scan of the wall x = 5 (world) taken while spinning: per-point time across 0.1 s.
LidarScan ScanOfWall(double rate, const Eigen::Isometry3d& T_imu_lidar) {
  LidarScan scan;
  scan.time_begin = 0.0;
  scan.time_end = 0.1;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double t = 0.1 * i / (n - 1);
    const double yaw = -0.5 + 1.0 * ((i * 37) % n) / n, pitch = -0.3 + 0.6 * ((i * 91) % n) / n;
    Eigen::Isometry3d T_world_imu = Eigen::Isometry3d::Identity();
    T_world_imu.linear() = so3::Exp(Eigen::Vector3d(0, 0, rate * t));
    const Eigen::Isometry3d T_world_lidar = T_world_imu * T_imu_lidar;
    const Eigen::Vector3d dir_lidar(std::cos(pitch) * std::cos(yaw),
                                    std::cos(pitch) * std::sin(yaw), std::sin(pitch));
    const Eigen::Vector3d dir = T_world_lidar.linear() * dir_lidar;
    const Eigen::Vector3d origin = T_world_lidar.translation();
    const double range = (5.0 - origin.x()) / dir.x();
    LidarPoint pt;
    pt.time = t;
    pt.p_lidar = (range * dir_lidar).cast<float>();
    scan.points.push_back(pt);
  }
  return scan;
}

double MaxWallError(const std::vector<Eigen::Vector3d>& pts, const Eigen::Isometry3d& T) {
  double worst = 0.0;
  for (const auto& p : pts) worst = std::max(worst, std::abs((T * p).x() - 5.0));
  return worst;
}

TEST(Undistort, SpinningScanOfAWallIsFlatAfterUndistortion) {
  const double rate = 2.0;  // rad/s, a fast turn
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  T_imu_lidar.translation() = Eigen::Vector3d(0.04165, 0.02326, -0.0284);
  const LidarScan scan = ScanOfWall(rate, T_imu_lidar);
  NavState start;
  const ImuPropagation motion(start, SpinningImu(rate, 0.2), scan.time_end, ImuNoiseParams());
  const Eigen::Isometry3d T_end = motion.PoseAt(scan.time_end);
  EXPECT_NEAR(so3::Log(T_end.linear()).z(), rate * scan.time_end, 1e-9);

  const std::vector<Eigen::Vector3d> fixed = UndistortScan(scan, motion, T_imu_lidar);
  const Eigen::Isometry3d T_world_lidar_end = T_end * T_imu_lidar;
  EXPECT_LT(MaxWallError(fixed, T_world_lidar_end), 1e-4);  // float storage: ~1e-6 m

  std::vector<Eigen::Vector3d> raw;  // every point as if measured at the scan end
  for (const auto& pt : scan.points) raw.push_back(pt.p_lidar.cast<double>());
  EXPECT_GT(MaxWallError(raw, T_world_lidar_end), 0.3);
}

// Between two integration steps (400 Hz) the rotation is the slerp of the steps' rotations,
// for a slow turn, one fast enough that each step turns 0.75 degrees, and two whose steps'
// half-angles fall either side of where the small-angle series gives way to the library's
// sine (30 and 60 rad/s); a still platform takes the linear branch and must not divide by a
// zero sine.
TEST(Undistort, PoseAtSlerpsBetweenIntegrationSteps) {
  for (const double rate : {0.0, 0.3, 5.0, 30.0, 60.0}) {
    const ImuPropagation motion(NavState(), SpinningImu(rate, 0.2), 0.1, ImuNoiseParams());
    for (int k = 0; k < 40; ++k) {
      const double ta = k / 400.0, tb = (k + 1) / 400.0;
      const Eigen::Quaterniond qa(motion.PoseAt(ta).linear());
      const Eigen::Quaterniond qb(motion.PoseAt(tb).linear());
      for (const double u : {0.1, 0.5, 0.9}) {
        const Eigen::Isometry3d T = motion.PoseAt(ta + u * (tb - ta));
        ASSERT_TRUE(T.linear().allFinite()) << rate;
        EXPECT_LT((T.linear() - qa.slerp(u, qb).toRotationMatrix()).norm(), 1e-12)
            << rate << " " << k << " " << u;
      }
    }
  }
}

// The cursor walks the steps instead of searching them, for any order of times: it must give
// PoseAt's very numbers, forwards, repeated, backwards and outside the interval.
TEST(Undistort, CursorGivesPoseAtsNumbersInAnyOrder) {
  const ImuPropagation motion(NavState(), SpinningImu(2.0, 0.2), 0.1, ImuNoiseParams());
  std::vector<double> times;
  for (int k = 0; k <= 300; ++k) times.push_back(k / 3000.0);  // forwards, 10 per step
  times.insert(times.end(), {0.1, 0.1, 0.05, 0.0125, 0.0125, 0.09, -1.0, 0.03, 5.0, 0.02});
  ImuPropagation::Cursor cursor(motion);
  for (const double t : times) {
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
    cursor.PoseAt(t, &R, &p);
    const Eigen::Isometry3d T = motion.PoseAt(t);
    EXPECT_EQ(R, T.linear()) << t;
    EXPECT_EQ(p, T.translation()) << t;
  }
}

TEST(Undistort, PoseAtClampsOutsideTheInterval) {
  NavState start;
  start.p_world_imu = Eigen::Vector3d(1, 2, 3);
  const ImuPropagation motion(start, SpinningImu(1.0, 0.2), 0.1, ImuNoiseParams());
  EXPECT_LT((motion.PoseAt(-1.0).translation() - start.p_world_imu).norm(), 1e-12);
  EXPECT_LT((motion.PoseAt(5.0).translation() - motion.end().p_world_imu).norm(), 1e-12);
}

}  // namespace
}  // namespace ealio::lio
