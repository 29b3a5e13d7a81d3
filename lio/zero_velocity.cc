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
  RequirePositive(params.max_horizontal_deviation, "max_horizontal_deviation");
  RequirePositive(params.max_speed, "max_speed");
  RequirePositive(params.velocity_sigma, "velocity_sigma");
  if (params.min_samples < 2) throw std::invalid_argument("zero_velocity.min_samples must be >= 2");
}

RestReading RestReadingOf(const NavState& state, const Eigen::Vector3d& gravity_world) {
  RestReading r;
  r.gyro = state.bias_gyro;
  r.specific_force = state.q_world_imu.conjugate() * (-gravity_world) + state.bias_acc;
  r.speed = state.v_world.norm();
  return r;
}

StillnessTest TestStillness(const std::vector<ImuSample>& samples, double t0, double t1,
                            const RestReading& rest, const ZeroVelocityParams& params) {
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
  out.gyro_rate = (s.gyro_mean - rest.gyro).norm();
  const Eigen::Vector3d up = rest.specific_force.normalized();
  const Eigen::Vector3d deviation = s.acc_mean - rest.specific_force;
  out.gravity_deviation = std::abs(deviation.dot(up));
  out.horizontal_deviation = (deviation - deviation.dot(up) * up).norm();
  out.still = out.acc_std < params.max_acc_std && out.gyro_std < params.max_gyro_std &&
              out.gyro_rate < params.max_gyro_rate &&
              out.gravity_deviation < params.max_gravity_deviation &&
              out.horizontal_deviation < params.max_horizontal_deviation &&
              rest.speed < params.max_speed;
  return out;
}

}  // namespace ealio::lio
