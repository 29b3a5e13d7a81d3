#include "lio/imu_initializer.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ealio::lio {
namespace {

// Samples per motion-onset test: long enough for a mean, short enough to stop near the onset.
constexpr double kChunkSeconds = 0.2;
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

ImuStats ImuStatsOf(std::vector<ImuSample>::const_iterator begin,
                    std::vector<ImuSample>::const_iterator end) {
  const double n = static_cast<double>(std::max<std::ptrdiff_t>(1, end - begin));
  ImuStats s{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
             Eigen::Vector3d::Zero()};
  for (auto it = begin; it != end; ++it) {
    s.acc_mean += it->acc / n;
    s.gyro_mean += it->gyro / n;
  }
  for (auto it = begin; it != end; ++it) {
    s.acc_std += (it->acc - s.acc_mean).cwiseAbs2() / n;
    s.gyro_std += (it->gyro - s.gyro_mean).cwiseAbs2() / n;
  }
  s.acc_std = s.acc_std.cwiseSqrt();
  s.gyro_std = s.gyro_std.cwiseSqrt();
  return s;
}

bool ImuInitializer::SettleFirstWindow(double now) {
  const ImuStats s = ImuStatsOf(window_.begin(), window_.end());
  // A unit error shows whether the platform is still or not (no motion keeps the mean
  // specific force of a whole window at a third or three times gravity), and it also
  // inflates the spread past max_acc_std: judged first, so it is named, not taken for motion.
  const double ratio = s.acc_mean.norm() / params_.gravity;
  if (!(ratio > 1.0 / kUnitErrorRatio && ratio < kUnitErrorRatio)) ThrowUnitError(s.acc_mean);
  const double acc_std = s.acc_std.maxCoeff(), gyro_std = s.gyro_std.maxCoeff();
  if (acc_std > params_.max_acc_std || gyro_std > params_.max_gyro_std) {
    std::ostringstream why;
    why << "IMU not still at t=" << now << " (acc std " << acc_std << " m/s^2, gyro std "
        << gyro_std << " rad/s); initialisation window restarted";
    last_rejection_ = why.str();
    window_.clear();
    return false;
  }
  if (std::abs(s.acc_mean.norm() - params_.gravity) > params_.gravity_tolerance) {
    ThrowUnitError(s.acc_mean);
  }
  return true;
}

bool ImuInitializer::ChunkShowsMotion() const {
  const auto split = window_.begin() + static_cast<std::ptrdiff_t>(chunk_begin_);
  const ImuStats still = ImuStatsOf(window_.begin(), split),
                 chunk = ImuStatsOf(split, window_.end());
  const double n_still = static_cast<double>(chunk_begin_);
  const double n_chunk = static_cast<double>(window_.size() - chunk_begin_);
  const double k = params_.onset_sigma, se = std::sqrt(1.0 / n_still + 1.0 / n_chunk);
  // A floor under the noise: a quantised or noise-free stream must not read any change as
  // motion, nor a change of a few micro-g.
  const Eigen::Vector3d acc_noise = still.acc_std.cwiseMax(1e-4);
  const Eigen::Vector3d gyro_noise = still.gyro_std.cwiseMax(1e-5);
  const bool mean_moved =
      ((chunk.acc_mean - still.acc_mean).array().abs() > k * se * acc_noise.array()).any() ||
      ((chunk.gyro_mean - still.gyro_mean).array().abs() > k * se * gyro_noise.array()).any();
  const bool noise_grew = (chunk.acc_std.array() > k * acc_noise.array()).any() ||
                          (chunk.gyro_std.array() > k * gyro_noise.array()).any();
  return mean_moved || noise_grew;
}

ImuInitResult ImuInitializer::Finish(size_t still_samples) const {
  const auto end = window_.begin() + static_cast<std::ptrdiff_t>(still_samples);
  const ImuStats s = ImuStatsOf(window_.begin(), end);
  ImuInitResult out;
  out.samples = static_cast<int>(still_samples);
  out.state.time = window_[still_samples - 1].time;
  // At rest the specific force points up: rotate it onto +z (the yaw is unobservable: 0).
  out.state.q_world_imu =
      Eigen::Quaterniond::FromTwoVectors(s.acc_mean.normalized(), Eigen::Vector3d::UnitZ());
  out.state.bias_gyro = s.gyro_mean;
  return out;
}

std::optional<ImuInitResult> ImuInitializer::Add(const ImuSample& sample) {
  window_.push_back(sample);
  const double span = window_.back().time - window_.front().time;
  if (!settled_) {
    if (span < params_.duration || !SettleFirstWindow(sample.time)) return std::nullopt;
    settled_ = true;
    chunk_begin_ = window_.size();
    if (params_.max_duration <= params_.duration) return Finish(window_.size());
    return std::nullopt;
  }
  if (sample.time - window_[chunk_begin_ - 1].time < kChunkSeconds) return std::nullopt;
  if (ChunkShowsMotion()) return Finish(chunk_begin_);
  chunk_begin_ = window_.size();
  if (span >= params_.max_duration) return Finish(window_.size());
  return std::nullopt;
}

}  // namespace ealio::lio
