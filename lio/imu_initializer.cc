#include "lio/imu_initializer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ealio::lio {
namespace {

double MaxAxisStd(const std::vector<Eigen::Vector3d>& v, const Eigen::Vector3d& mean) {
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const auto& x : v) var += (x - mean).cwiseAbs2();
  return std::sqrt(var.maxCoeff() / std::max<size_t>(1, v.size()));
}

// A window's mean specific force this many times gravity, or less than 1/this, is a unit error.
constexpr double kUnitErrorRatio = 3.0;

}  // namespace

void ImuInitializer::ThrowUnitError(const Eigen::Vector3d& acc_mean) const {
  std::ostringstream why;
  why << "mean specific force over " << params_.duration << " s of IMU data is " << acc_mean.norm()
      << " m/s^2, expected " << params_.gravity
      << ": check the IMU acceleration unit (input.imu_acc_unit: g or m/s2) in the config";
  throw std::runtime_error(why.str());
}

std::optional<ImuInitResult> ImuInitializer::Add(const ImuSample& sample) {
  window_.push_back(sample);
  if (window_.back().time - window_.front().time < params_.duration) return std::nullopt;

  std::vector<Eigen::Vector3d> acc, gyro;
  Eigen::Vector3d acc_mean = Eigen::Vector3d::Zero(), gyro_mean = Eigen::Vector3d::Zero();
  for (const ImuSample& s : window_) {
    acc.push_back(s.acc);
    gyro.push_back(s.gyro);
    acc_mean += s.acc / window_.size();
    gyro_mean += s.gyro / window_.size();
  }
  // A unit error shows whether the platform is still or not (no motion keeps the mean
  // specific force of a whole window at a third or three times gravity), and it also
  // inflates the spread past max_acc_std: judged first, so it is named, not taken for motion.
  const double ratio = acc_mean.norm() / params_.gravity;
  if (!(ratio > 1.0 / kUnitErrorRatio && ratio < kUnitErrorRatio)) ThrowUnitError(acc_mean);
  const double acc_std = MaxAxisStd(acc, acc_mean), gyro_std = MaxAxisStd(gyro, gyro_mean);
  if (acc_std > params_.max_acc_std || gyro_std > params_.max_gyro_std) {
    std::ostringstream why;
    why << "IMU not still at t=" << sample.time << " (acc std " << acc_std << " m/s^2, gyro std "
        << gyro_std << " rad/s); initialisation window restarted";
    last_rejection_ = why.str();
    window_.clear();
    return std::nullopt;
  }
  if (std::abs(acc_mean.norm() - params_.gravity) > params_.gravity_tolerance) {
    ThrowUnitError(acc_mean);
  }
  ImuInitResult out;
  out.samples = static_cast<int>(window_.size());
  out.state.time = window_.back().time;
  // At rest the specific force points up: rotate it onto +z (the yaw is unobservable: 0).
  out.state.q_world_imu =
      Eigen::Quaterniond::FromTwoVectors(acc_mean.normalized(), Eigen::Vector3d::UnitZ());
  out.state.bias_gyro = gyro_mean;
  return out;
}

}  // namespace ealio::lio
