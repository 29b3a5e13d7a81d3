// Stillness detection for zero-velocity updates (factors/zero_velocity_factor.h): is the
// platform at rest over a scan's interval? Decided from the IMU samples of that interval, as
// the still start is (lio/imu_initializer.h): at rest the specific force is gravity's
// reaction plus bias and noise, and the angular rate is the gyroscope bias plus noise. A
// moving platform shows more: a wheeled robot's chassis vibrates, a carried sensor sways, and
// a change of speed or heading shows in the means: the angular rate's against the gyroscope
// bias, the specific force's against what rest at the state's attitude would read. A smooth,
// vibration-free change of speed leaves the force's magnitude at gravity's (braking at 0.5
// m/s^2 moves it by 0.013 m/s^2), so it is its direction in the IMU frame that tells. And
// the IMU cannot tell rest from a smooth drive at constant speed: a platform comes to rest
// only through a deceleration, which the state's speed, propagated by the IMU, has followed.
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
  // ... and the mean specific force is this close to the one rest would give (RestReading)
  // along gravity (where a still start leaves the accelerometer bias unresolved) ...
  double max_gravity_deviation = 0.1;  // m/s^2
  // ... and across it, where a change of speed shows ...
  double max_horizontal_deviation = 0.05;  // m/s^2
  // ... and the state's speed, predicted by the IMU to the interval's end, is below this.
  double max_speed = 0.2;         // m/s
  int min_samples = 8;            // an interval with fewer is never called still
  double velocity_sigma = 0.005;  // m/s, the zero-velocity factor's standard deviation
};

// Throws std::invalid_argument naming the key of a value out of range.
void Validate(const ZeroVelocityParams& params);

struct StillnessTest {
  bool still = false;
  int samples = 0;
  double acc_std = 0.0;    // m/s^2, largest axis
  double gyro_std = 0.0;   // rad/s, largest axis
  double gyro_rate = 0.0;  // rad/s, |mean - bias|
  // m/s^2, the mean specific force less the one at rest, along gravity (magnitude) and across.
  double gravity_deviation = 0.0;
  double horizontal_deviation = 0.0;
};

// What the IMU would read at rest, by the state.
struct RestReading {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();  // rad/s: the gyroscope bias
  // m/s^2, IMU frame: gravity's reaction at the state's attitude plus the accelerometer bias.
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();
  double speed = 0.0;  // m/s, the state's: rest needs it near zero
};

// The reading of `state` (`gravity_world` points down).
RestReading RestReadingOf(const NavState& state, const Eigen::Vector3d& gravity_world);

// The test over the samples with time in [t0, t1] against `rest`.
StillnessTest TestStillness(const std::vector<ImuSample>& samples, double t0, double t1,
                            const RestReading& rest, const ZeroVelocityParams& params);

}  // namespace ealio::lio
