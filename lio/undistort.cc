#include "lio/undistort.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ealio::lio {

ImuPropagation::ImuPropagation(const NavState& start, const std::vector<ImuSample>& samples,
                               double t_end, const ImuNoiseParams& noise)
    : ImuPropagation(start, samples, t_end, noise, GravityVector(noise.gravity)) {}

ImuPropagation::ImuPropagation(const NavState& start, const std::vector<ImuSample>& samples,
                               double t_end, const ImuNoiseParams& noise,
                               const Eigen::Vector3d& gravity, const AccNoiseShape& shape)
    : preintegration_(start.bias_acc, start.bias_gyro, noise, shape), end_(start) {
  poses_.push_back({start.time, start.q_world_imu, start.p_world_imu});
  if (t_end > start.time) {
    preintegration_.IntegrateSamples(samples, start.time, t_end, [&](double t) {
      const NavState s = preintegration_.Predict(start, gravity);
      poses_.push_back({t, s.q_world_imu, s.p_world_imu});
    });
  }
  end_ = preintegration_.Predict(start, gravity);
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

namespace {

// Points per chunk of a parallel undistortion (about 30 us of work).
constexpr std::size_t kPointsPerChunk = 1024;

// sin(x) for the half-angles of one integration step (a few mrad): below 0.04 rad the series
// is exact to rounding (the first term left out, x^9 / 9!, is below 2e-17 x), at a fraction
// of the cost of the library's sin, and undistortion takes two per point.
double SinOfSmall(double x) {
  if (std::abs(x) >= 0.04) return std::sin(x);
  const double x2 = x * x;
  return x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0)));
}

}  // namespace

std::size_t ImuPropagation::NextPose(double t, std::size_t from) const {
  const auto later = [t](const Stamped& s) { return s.time > t; };
  if (from > 0 && from <= poses_.size() && poses_[from - 1].time <= t) {
    // Most calls land in the step of the call before, or the next one.
    for (std::size_t k = from; k < poses_.size() && k < from + 4; ++k) {
      if (later(poses_[k])) return k;
    }
    if (from + 4 >= poses_.size()) return poses_.size();
  }
  return static_cast<std::size_t>(
      std::upper_bound(poses_.begin(), poses_.end(), t,
                       [](double time, const Stamped& s) { return time < s.time; }) -
      poses_.begin());
}

void ImuPropagation::Interpolate(double t, std::size_t next, Eigen::Matrix3d* R,
                                 Eigen::Vector3d* p) const {
  if (next == 0 || next == poses_.size()) {
    const Stamped& s = next == 0 ? poses_.front() : poses_.back();
    *R = s.q.toRotationMatrix();
    *p = s.p;
    return;
  }
  const Stamped& b = poses_[next];
  const Stamped& a = poses_[next - 1];
  const double u = b.time > a.time ? (t - a.time) / (b.time - a.time) : 0.0;
  // Eigen's slerp(u), with the step's acos and sin taken once: most of the cost of a pose,
  // and undistortion asks for thousands of poses per scan.
  const SlerpStep& s = steps_[next - 1];
  double scale0 = 1.0 - u;
  double scale1 = u;
  if (!s.linear) {
    scale0 = SinOfSmall((1.0 - u) * s.theta) / s.sin_theta;
    scale1 = SinOfSmall(u * s.theta) / s.sin_theta;
  }
  if (s.flip) scale1 = -scale1;
  *R = Eigen::Quaterniond(scale0 * a.q.coeffs() + scale1 * b.q.coeffs()).toRotationMatrix();
  *p = a.p + u * (b.p - a.p);
}

Eigen::Isometry3d ImuPropagation::PoseAt(double t) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  Interpolate(t, NextPose(t, 0), &R, &p);
  T.linear() = R;
  T.translation() = p;
  return T;
}

void ImuPropagation::Cursor::PoseAt(double t, Eigen::Matrix3d* R, Eigen::Vector3d* p) {
  next_ = motion_.NextPose(t, next_);
  motion_.Interpolate(t, next_, R, p);
}

std::vector<Eigen::Vector3d> UndistortScan(const LidarScan& scan, const ImuPropagation& motion,
                                           const Eigen::Isometry3d& T_imu_lidar, ThreadPool* pool) {
  const Eigen::Isometry3d T_lidar_world =
      T_imu_lidar.inverse() * motion.PoseAt(motion.end().time).inverse();
  const Eigen::Matrix3d R_lw = T_lidar_world.linear();
  const Eigen::Vector3d t_lw = T_lidar_world.translation();
  const Eigen::Matrix3d R_il = T_imu_lidar.linear();
  const Eigen::Vector3d t_il = T_imu_lidar.translation();
  std::vector<Eigen::Vector3d> out(scan.points.size());
  // Each chunk walks the IMU steps with its own cursor: a pose depends on its time alone, so
  // the chunks give the points of one walk over the whole scan.
  ForChunks(pool, out.size(), kPointsPerChunk, [&](std::size_t begin, std::size_t end) {
    ImuPropagation::Cursor cursor(motion);
    // Points share a few distinct times per integration step; reuse the relative pose.
    double cached_time = -1e300;
    Eigen::Matrix3d R_end_imu = Eigen::Matrix3d::Identity();
    Eigen::Vector3d t_end_imu = Eigen::Vector3d::Zero();
    for (std::size_t i = begin; i < end; ++i) {
      const LidarPoint& pt = scan.points[i];
      if (pt.time != cached_time) {
        cached_time = pt.time;
        Eigen::Matrix3d R;
        Eigen::Vector3d p;
        cursor.PoseAt(pt.time, &R, &p);
        R_end_imu = R_lw * R;
        t_end_imu = R_lw * p + t_lw;
      }
      out[i] = R_end_imu * (R_il * pt.p_lidar.cast<double>() + t_il) + t_end_imu;
    }
  });
  return out;
}

std::vector<Eigen::Vector3d> UndistortScan(const LidarScan& scan,
                                           const ConstantVelocityModel& model,
                                           const Eigen::Isometry3d& T_imu_lidar, ThreadPool* pool) {
  const Eigen::Isometry3d T_lidar_imu = T_imu_lidar.inverse();
  std::vector<Eigen::Vector3d> out(scan.points.size());
  ForChunks(pool, out.size(), kPointsPerChunk, [&](std::size_t begin, std::size_t end) {
    double cached_time = -1e300;
    Eigen::Isometry3d T_end_point = Eigen::Isometry3d::Identity();  // LiDAR at end <- at t
    for (std::size_t i = begin; i < end; ++i) {
      const LidarPoint& pt = scan.points[i];
      if (pt.time != cached_time) {
        cached_time = pt.time;
        T_end_point = T_lidar_imu * model.Motion(pt.time - scan.time_end) * T_imu_lidar;
      }
      out[i] = T_end_point * pt.p_lidar.cast<double>();
    }
  });
  return out;
}

}  // namespace ealio::lio
