// Static IMU initialisation: gravity direction and gyroscope bias from a still start.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.h"

namespace ealio::lio {

struct ImuInitParams {
  double duration = 1.0;  // seconds of still data at least
  // While the platform stays still the average goes on, up to this many seconds, and ends
  // at the first sign of motion: the whole still start averages the accelerometer's noise
  // down (its residual sets the tilt and bias error that dead reckoning integrates). At most
  // `duration` (the default): a fixed window of `duration`. Measured on the suite, the longer
  // average cost the demo 3.8 mm of RMSE (its first map is then built while moving) and did
  // not save the tunnel; zero-velocity updates use the rest of a still start instead.
  double max_duration = 1.0;
  // Motion onset: a chunk of samples whose mean specific force or angular rate leaves the
  // still average by this many standard errors (from the still data's own noise), or whose
  // noise grows by this factor squared in variance.
  double onset_sigma = 6.0;
  double max_acc_std = 0.2;        // m/s^2: above this the platform is moving
  double max_gyro_std = 0.05;      // rad/s
  double gravity = 9.80665;        // expected magnitude of the mean specific force
  double gravity_tolerance = 0.5;  // m/s^2: a larger mismatch means wrong units or scale
};

struct ImuInitResult {
  NavState state;  // rotation levelled (yaw 0), zero velocity and position, gyro bias set
  int samples = 0;
};

// Per-axis mean and standard deviation (dividing by n) of a run of IMU samples: what the still
// start and the zero-velocity test (lio/zero_velocity.h) judge stillness by.
struct ImuStats {
  Eigen::Vector3d acc_mean, acc_std, gyro_mean, gyro_std;
};
ImuStats ImuStatsOf(std::vector<ImuSample>::const_iterator begin,
                    std::vector<ImuSample>::const_iterator end);

class ImuInitializer {
 public:
  explicit ImuInitializer(const ImuInitParams& params) : params_(params) {}

  // Adds a sample; returns the initial state once the still start is over: `duration` of still
  // data, extended while the platform stays still (see max_duration); the state is at the
  // last still sample. While the platform moves before that, the window restarts. Throws
  // std::runtime_error when the mean specific force is far from the configured gravity (e.g.
  // acceleration in g read as m/s^2): at rest beyond gravity_tolerance, moving or not beyond
  // a factor of 3.
  std::optional<ImuInitResult> Add(const ImuSample& sample);

  // The reason the last window was restarted, empty if none.
  const std::string& last_rejection() const { return last_rejection_; }

 private:
  // The first `duration` of data: still (else the window restarts), gravity as configured.
  bool SettleFirstWindow(double now);
  // The chunk [chunk_begin_, end) against the still samples before it.
  bool ChunkShowsMotion() const;
  ImuInitResult Finish(size_t still_samples) const;
  [[noreturn]] void ThrowUnitError(const Eigen::Vector3d& acc_mean) const;

  ImuInitParams params_;
  std::vector<ImuSample> window_;
  bool settled_ = false;    // the first `duration` was still; extending
  size_t chunk_begin_ = 0;  // the samples before it are still
  std::string last_rejection_;
};

}  // namespace ealio::lio
