// Static IMU initialisation: gravity direction and gyroscope bias from a still start.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.h"

namespace ealio::lio {

struct ImuInitParams {
  double duration = 1.0;           // seconds of still data to average
  double max_acc_std = 0.2;        // m/s^2: above this the platform is moving
  double max_gyro_std = 0.05;      // rad/s
  double gravity = 9.80665;        // expected magnitude of the mean specific force
  double gravity_tolerance = 0.5;  // m/s^2: a larger mismatch means wrong units or scale
};

struct ImuInitResult {
  NavState state;  // rotation levelled (yaw 0), zero velocity and position, gyro bias set
  int samples = 0;
};

class ImuInitializer {
 public:
  explicit ImuInitializer(const ImuInitParams& params) : params_(params) {}

  // Adds a sample; returns the initial state once `duration` of still data is collected.
  // While the platform moves, the window restarts. Throws std::runtime_error when the mean
  // specific force is far from the configured gravity (e.g. acceleration in g read as m/s^2):
  // at rest beyond gravity_tolerance, moving or not beyond a factor of 3.
  std::optional<ImuInitResult> Add(const ImuSample& sample);

  // The reason the last window was restarted, empty if none.
  const std::string& last_rejection() const { return last_rejection_; }

 private:
  [[noreturn]] void ThrowUnitError(const Eigen::Vector3d& acc_mean) const;

  ImuInitParams params_;
  std::vector<ImuSample> window_;
  std::string last_rejection_;
};

}  // namespace ealio::lio
