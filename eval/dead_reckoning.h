// The IMU-only bound of a sequence: the positions that integrating the accelerometer gives
// when everything else is known, namely the attitude at every instant (the reference's), the
// initial position and velocity (the reference's), and the accelerometer bias (given at the
// start and, if known, at the end, taken linear in between). What remains is the error of
// the accelerometer's white noise and bias walk. Along a direction that no other sensor
// measures (the axis of a featureless tunnel) no estimator can be expected to do better, so
// the APE of this trajectory is the floor an estimator's drift along that direction sits on.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"

namespace ealio::eval {

struct DeadReckoningParams {
  Eigen::Vector3d bias_acc_start = Eigen::Vector3d::Zero();  // m/s^2, IMU frame
  std::optional<Eigen::Vector3d> bias_acc_end;               // none: constant bias
  // > 0: the start bias is instead what a static start of this many seconds tells, with the
  // attitude known: the mean specific force minus gravity's reaction. Its error is the
  // accelerometer noise averaged over the still time, the least any static alignment makes.
  double static_bias_seconds = 0.0;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.80665);  // world frame, m/s^2
  // Dead-reckon only the position along this world direction and take the rest from the
  // reference (the other directions being measured by other sensors); none: all three.
  std::optional<Eigen::Vector3d> axis;
};

// Integrates `imu` (specific force in m/s^2 of the IMU, which must be the reference's body
// frame) from the first reference pose the IMU covers, with the reference's attitude slerped
// to each sample's time and the trapezoidal rule. Returns one pose per reference pose inside
// the IMU's time span, with the reference's attitude and the dead-reckoned position. Throws
// EvalError: kEmptyTrajectory (no IMU sample or fewer than two reference poses),
// kBadTimestamps (stamps not finite or not increasing), kBadPose (a reference pose that
// ValidateTrajectory rejects), kBadParameter (the IMU does not
// overlap the reference, or a bias, the gravity or the axis is not finite or the axis is 0, or
// static_bias_seconds is negative or covers no IMU sample).
std::vector<StampedPose> DeadReckon(const std::vector<ImuSample>& imu,
                                    const std::vector<StampedPose>& reference,
                                    const DeadReckoningParams& params);

}  // namespace ealio::eval
