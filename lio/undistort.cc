#include "lio/undistort.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  for (std::size_t k = 0; k + 1 < poses_.size(); ++k) {
    steps_.push_back(MakeSlerpStep(poses_[k].q, poses_[k + 1].q));
  }
}

ImuPropagation::SlerpStep ImuPropagation::MakeSlerpStep(const Eigen::Quaterniond& a,
                                                        const Eigen::Quaterniond& b) {
  SlerpStep s;
  const double d = a.dot(b);
  const double abs_d = std::abs(d);
  s.flip = d < 0.0;
  s.linear = abs_d >= 1.0 - std::numeric_limits<double>::epsilon();
  if (!s.linear) {
    s.theta = std::acos(abs_d);
    s.sin_theta = std::sin(s.theta);
  }
  return s;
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
  // Eigen's slerp(u), with the step's acos and sin taken once: most of the cost of a pose,
  // and undistortion asks for thousands of poses per scan.
  const SlerpStep& s = steps_[static_cast<std::size_t>(it - poses_.begin()) - 1];
  double scale0 = 1.0 - u;
  double scale1 = u;
  if (!s.linear) {
    scale0 = std::sin((1.0 - u) * s.theta) / s.sin_theta;
    scale1 = std::sin(u * s.theta) / s.sin_theta;
  }
  if (s.flip) scale1 = -scale1;
  T.linear() = Eigen::Quaterniond(scale0 * a.q.coeffs() + scale1 * b.q.coeffs()).toRotationMatrix();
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
