#include "lio/zero_velocity.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "lio/imu_initializer.h"

namespace ealio::lio {
namespace {

void RequirePositive(double value, const std::string& key) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw std::invalid_argument("zero_velocity." + key + " must be finite and positive");
  }
}

}  // namespace

void Validate(const ZeroVelocityParams& params) {
  RequirePositive(params.max_acc_std, "max_acc_std");
  RequirePositive(params.max_gyro_std, "max_gyro_std");
  RequirePositive(params.max_gyro_rate, "max_gyro_rate");
  RequirePositive(params.max_gravity_deviation, "max_gravity_deviation");
  RequirePositive(params.velocity_sigma, "velocity_sigma");
  if (params.min_samples < 2) throw std::invalid_argument("zero_velocity.min_samples must be >= 2");
}

StillnessTest TestStillness(const std::vector<ImuSample>& samples, double t0, double t1,
                            const Eigen::Vector3d& gyro_bias, double gravity,
                            const ZeroVelocityParams& params) {
  // The samples are in time order (Odometry::ImuCovering's).
  const auto by_time = [](const ImuSample& s, double t) { return s.time < t; };
  const auto begin = std::lower_bound(samples.begin(), samples.end(), t0, by_time);
  const auto end = std::upper_bound(samples.begin(), samples.end(), t1,
                                    [](double t, const ImuSample& s) { return t < s.time; });
  StillnessTest out;
  out.samples = static_cast<int>(std::max<std::ptrdiff_t>(0, end - begin));
  if (out.samples < params.min_samples) return out;
  const ImuStats s = ImuStatsOf(begin, end);
  out.acc_std = s.acc_std.maxCoeff();
  out.gyro_std = s.gyro_std.maxCoeff();
  out.gyro_rate = (s.gyro_mean - gyro_bias).norm();
  out.gravity_deviation = std::abs(s.acc_mean.norm() - gravity);
  out.still = out.acc_std < params.max_acc_std && out.gyro_std < params.max_gyro_std &&
              out.gyro_rate < params.max_gyro_rate &&
              out.gravity_deviation < params.max_gravity_deviation;
  return out;
}

}  // namespace ealio::lio
