// A program outside ealio's tree that links ealio::ealio from an installed package and drives
// the odometry from code, without bags: a still platform in a closed room must stay put.
#include <cmath>
#include <cstdio>
#include <vector>

#include "lio/odometry.h"

namespace {

constexpr double kGravity = 9.80665;

// The range from the room's centre to its walls (a 12 x 10 x 4 m box) along a unit direction.
double RangeInRoom(const Eigen::Vector3d& d) {
  const Eigen::Vector3d half(6.0, 5.0, 2.0);
  double t = 1e9;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) > 1e-9) t = std::min(t, half[i] / std::abs(d[i]));
  }
  return t;
}

// A non-repetitive pattern: every scan starts at another phase, as a Livox does.
ealio::LidarScan RoomScan(double t_begin, int index) {
  ealio::LidarScan scan;
  scan.time_begin = t_begin;
  scan.time_end = t_begin + 0.1;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double phase = 0.618034 * index;
    const double az = 2.0 * M_PI * (7.0 * i / n + phase), el = -0.9 + 1.8 * ((i * 37) % n) / n;
    const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    ealio::LidarPoint p;
    p.time = t_begin + 0.1 * i / n;
    p.p_lidar = (RangeInRoom(d) * d).cast<float>();
    scan.points.push_back(p);
  }
  return scan;
}

}  // namespace

int main() {
  ealio::lio::OdometryParams params;  // the defaults of every module
  ealio::lio::Odometry odometry(params);
  std::vector<ealio::lio::Estimate> estimates;
  odometry.SetCallback([&](const ealio::lio::Estimate& e) { estimates.push_back(e); });
  for (int k = 0; k <= 400 * 4; ++k) {  // 4 s still, IMU at 400 Hz, LiDAR at 10 Hz
    const double t = k / 400.0;
    odometry.AddImu({t, Eigen::Vector3d(0, 0, kGravity), Eigen::Vector3d::Zero()});
    if (k % 40 == 0 && k > 0) odometry.AddScan(RoomScan(t - 0.1, k / 40));
  }
  if (estimates.size() < 20) {
    std::printf("consumer: only %zu estimates\n", estimates.size());
    return 1;
  }
  const ealio::lio::Estimate& last = estimates.back();
  std::printf("consumer: %zu estimates, last position %.4f %.4f %.4f, s_deg %.3f\n",
              estimates.size(), last.state.p_world_imu.x(), last.state.p_world_imu.y(),
              last.state.p_world_imu.z(), last.degeneracy.assessment.s_deg);
  return last.lidar_used && last.state.p_world_imu.norm() < 0.05 ? 0 : 1;
}
