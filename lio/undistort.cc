#include "lio/undistort.h"

#include <algorithm>

namespace ealio::lio {

ImuPropagation::ImuPropagation(const NavState& start, const std::vector<ImuSample>& samples,
                               double t_end, const ImuNoiseParams& noise)
    : preintegration_(start.bias_acc, start.bias_gyro, noise), end_(start) {
  poses_.push_back({start.time, start.q_world_imu, start.p_world_imu});
  if (t_end > start.time) {
    preintegration_.IntegrateSamples(samples, start.time, t_end, [&](double t) {
      const NavState s = preintegration_.Predict(start);
      poses_.push_back({t, s.q_world_imu, s.p_world_imu});
    });
  }
  end_ = preintegration_.Predict(start);
  end_.time = t_end;
}

Eigen::Isometry3d ImuPropagation::PoseAt(double t) const {
  auto it = std::lower_bound(poses_.begin(), poses_.end(), t,
                             [](const Stamped& s, double time) { return s.time < time; });
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (it == poses_.begin() || it == poses_.end()) {
    const Stamped& s = it == poses_.end() ? poses_.back() : poses_.front();
    T.linear() = s.q.toRotationMatrix();
    T.translation() = s.p;
    return T;
  }
  const Stamped& b = *it;
  const Stamped& a = *(it - 1);
  const double u = b.time > a.time ? (t - a.time) / (b.time - a.time) : 0.0;
  T.linear() = a.q.slerp(u, b.q).toRotationMatrix();
  T.translation() = a.p + u * (b.p - a.p);
  return T;
}

std::vector<Eigen::Vector3d> UndistortScan(const LidarScan& scan, const ImuPropagation& motion,
                                           const Eigen::Isometry3d& T_imu_lidar) {
  const Eigen::Isometry3d T_lidar_world =
      T_imu_lidar.inverse() * motion.PoseAt(motion.end().time).inverse();
  std::vector<Eigen::Vector3d> out;
  out.reserve(scan.points.size());
  // Points share a few distinct times per integration step; reuse the relative pose.
  double cached_time = -1e300;
  Eigen::Isometry3d T_end_lidar = Eigen::Isometry3d::Identity();
  for (const LidarPoint& pt : scan.points) {
    if (pt.time != cached_time) {
      cached_time = pt.time;
      T_end_lidar = T_lidar_world * motion.PoseAt(pt.time) * T_imu_lidar;
    }
    out.push_back(T_end_lidar * pt.p_lidar.cast<double>());
  }
  return out;
}

}  // namespace ealio::lio
