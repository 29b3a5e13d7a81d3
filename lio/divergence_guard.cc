#include "lio/divergence_guard.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ealio::lio {
namespace {

GuardVerdict Verdict(DivergenceReason reason, const char* what, double value, double bound,
                     const char* unit) {
  std::ostringstream ss;
  ss << what << " " << value << " " << unit << " exceeds " << bound << " " << unit;
  return {reason, ss.str()};
}

bool AllFinite(const NavState& s) {
  return s.p_world_imu.allFinite() && s.q_world_imu.coeffs().allFinite() && s.v_world.allFinite() &&
         s.bias_acc.allFinite() && s.bias_gyro.allFinite();
}

}  // namespace

const char* ToString(DivergenceReason reason) {
  switch (reason) {
    case DivergenceReason::kNone:
      return "";
    case DivergenceReason::kNonFinite:
      return "non_finite";
    case DivergenceReason::kSpeed:
      return "speed";
    case DivergenceReason::kAccBias:
      return "acc_bias";
    case DivergenceReason::kGyroBias:
      return "gyro_bias";
    case DivergenceReason::kJump:
      return "jump";
    case DivergenceReason::kSolverFailures:
      return "solver_failures";
    case DivergenceReason::kImuGap:
      return "imu_gap";
    case DivergenceReason::kLidarLost:
      return "lidar_lost";
  }
  return "";
}

DivergenceGuard::DivergenceGuard(const GuardParams& params) : params_(params) {
  if (!(params.max_speed > 0 && params.max_acc_bias > 0 && params.max_gyro_bias > 0 &&
        params.max_jump > 0 && params.max_jump_deg > 0 && params.max_solver_failures >= 1 &&
        params.reset_imu_gap > 0 && params.reset_velocity_sigma > 0 && params.max_lidar_gap > 0 &&
        params.max_clock_offset > 0 && params.max_clock_mismatch_scans >= 1)) {
    throw std::invalid_argument("guard: every bound must be positive");
  }
}

GuardVerdict DivergenceGuard::CheckBounds(const NavState& s) const {
  if (!AllFinite(s)) return {DivergenceReason::kNonFinite, "the state is not finite"};
  if (s.v_world.norm() > params_.max_speed) {
    return Verdict(DivergenceReason::kSpeed, "speed", s.v_world.norm(), params_.max_speed, "m/s");
  }
  if (s.bias_acc.norm() > params_.max_acc_bias) {
    return Verdict(DivergenceReason::kAccBias, "accelerometer bias", s.bias_acc.norm(),
                   params_.max_acc_bias, "m/s^2");
  }
  if (s.bias_gyro.norm() > params_.max_gyro_bias) {
    return Verdict(DivergenceReason::kGyroBias, "gyroscope bias", s.bias_gyro.norm(),
                   params_.max_gyro_bias, "rad/s");
  }
  return {};
}

GuardVerdict DivergenceGuard::Check(const NavState& predicted, const NavState& solved,
                                    bool solver_ok) {
  if (!params_.enabled) return {};
  solver_failures_ = solver_ok ? 0 : solver_failures_ + 1;
  if (solver_failures_ >= params_.max_solver_failures) {
    std::ostringstream ss;
    ss << solver_failures_ << " consecutive solver failures";
    return {DivergenceReason::kSolverFailures, ss.str()};
  }
  GuardVerdict bounds = CheckBounds(solved);
  if (bounds.diverged()) return bounds;
  const double jump = (solved.p_world_imu - predicted.p_world_imu).norm();
  if (jump > params_.max_jump) {
    return Verdict(DivergenceReason::kJump, "correction of the IMU prediction", jump,
                   params_.max_jump, "m");
  }
  const double jump_deg = solved.q_world_imu.angularDistance(predicted.q_world_imu) * 180 / M_PI;
  if (jump_deg > params_.max_jump_deg) {
    return Verdict(DivergenceReason::kJump, "attitude correction of the IMU prediction", jump_deg,
                   params_.max_jump_deg, "deg");
  }
  return {};
}

}  // namespace ealio::lio
