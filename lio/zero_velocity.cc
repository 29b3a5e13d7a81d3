#include "lio/zero_velocity.h"

#include <cmath>
#include <stdexcept>
#include <string>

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
  StillnessTest out;
  Eigen::Vector3d acc_sum = Eigen::Vector3d::Zero(), gyro_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_sq = Eigen::Vector3d::Zero(), gyro_sq = Eigen::Vector3d::Zero();
  for (const ImuSample& s : samples) {
    if (s.time < t0 || s.time > t1) continue;
    ++out.samples;
    acc_sum += s.acc;
    gyro_sum += s.gyro;
    acc_sq += s.acc.cwiseAbs2();
    gyro_sq += s.gyro.cwiseAbs2();
  }
  if (out.samples < params.min_samples) return out;
  const double n = out.samples;
  const Eigen::Vector3d acc_mean = acc_sum / n, gyro_mean = gyro_sum / n;
  // Per-axis variances from the sums; the means are near g and the bias, well within the
  // range where this loses nothing at double precision for a scan's few hundred samples.
  out.acc_std = (acc_sq / n - acc_mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt().maxCoeff();
  out.gyro_std = (gyro_sq / n - gyro_mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt().maxCoeff();
  out.gyro_rate = (gyro_mean - gyro_bias).norm();
  out.gravity_deviation = std::abs(acc_mean.norm() - gravity);
  out.still = out.acc_std < params.max_acc_std && out.gyro_std < params.max_gyro_std &&
              out.gyro_rate < params.max_gyro_rate &&
              out.gravity_deviation < params.max_gravity_deviation;
  return out;
}

}  // namespace ealio::lio
