// Stillness detection for zero-velocity updates (factors/zero_velocity_factor.h): is the
// platform at rest over a scan's interval? Decided from the IMU samples of that interval, as
// the still start is (lio/imu_initializer.h): at rest the specific force is gravity's
// reaction plus bias and noise, and the angular rate is the gyroscope bias plus noise. A
// moving platform shows more: a wheeled robot's chassis vibrates, a carried sensor sways, and
// a change of speed or heading shows in the means.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/types.h"

namespace ealio::lio {

struct ZeroVelocityParams {
  bool enabled = false;
  // Still when, over the interval, every axis' specific force varies by less than this
  // (standard deviation) ...
  double max_acc_std = 0.05;  // m/s^2
  // ... and every axis' angular rate by less than this ...
  double max_gyro_std = 0.01;  // rad/s
  // ... the mean angular rate less the gyroscope bias is below this ...
  double max_gyro_rate = 0.01;  // rad/s
  // ... and the mean specific force is this close to gravity's magnitude.
  double max_gravity_deviation = 0.1;  // m/s^2
  int min_samples = 8;                 // an interval with fewer is never called still
  double velocity_sigma = 0.005;       // m/s, the zero-velocity factor's standard deviation
};

// Throws std::invalid_argument naming the key of a value out of range.
void Validate(const ZeroVelocityParams& params);

struct StillnessTest {
  bool still = false;
  int samples = 0;
  double acc_std = 0.0;            // m/s^2, largest axis
  double gyro_std = 0.0;           // rad/s, largest axis
  double gyro_rate = 0.0;          // rad/s, |mean - bias|
  double gravity_deviation = 0.0;  // m/s^2, | |mean acc| - g |
};

// The test over the samples with time in [t0, t1].
StillnessTest TestStillness(const std::vector<ImuSample>& samples, double t0, double t1,
                            const Eigen::Vector3d& gyro_bias, double gravity,
                            const ZeroVelocityParams& params);

}  // namespace ealio::lio
