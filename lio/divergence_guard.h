// The divergence guard: after each solve, checks the estimate against physical bounds and
// against the IMU prediction it started from. A state that fails is not propagated; the
// odometry restarts from the last trusted one with a fresh map (see Odometry), and the scan
// is marked in scans.csv and summary.json.
#pragma once

#include <string>

#include "core/types.h"

namespace ealio::lio {

struct GuardParams {
  bool enabled = true;
  double max_speed = 30.0;            // m/s: faster than any platform ealio is configured for
  double max_acc_bias = 1.0;          // m/s^2: MEMS accelerometer biases are tenths of this
  double max_gyro_bias = 0.2;         // rad/s
  double max_jump = 1.0;              // m the solve may move the pose away from the IMU prediction
  double max_jump_deg = 10.0;         // deg, the same for the attitude
  int max_solver_failures = 3;        // consecutive failed solves
  double reset_imu_gap = 1.0;         // s: an IMU gap this long cannot be bridged; restart after
  double reset_velocity_sigma = 1.0;  // m/s, prior on the restarted state's velocity
  // Consecutive scans without enough LiDAR correspondences against a built map: the IMU
  // prediction has left the map (or the scene went blind); restart rather than drift on.
  int max_lidar_lost_scans = 10;
  double max_lidar_gap = 0.5;  // s between scans; a longer one is reported
  // s: LiDAR and IMU stamps further apart than this are reported as a clock mismatch; after
  // max_clock_mismatch_scans consecutive mismatched scans the odometry stops (throws).
  double max_clock_offset = 1.0;
  int max_clock_mismatch_scans = 100;
};

// Why a state was rejected; kNone for a trusted one.
enum class DivergenceReason {
  kNone,
  kNonFinite,
  kSpeed,
  kAccBias,
  kGyroBias,
  kJump,
  kSolverFailures,
  kImuGap,
  kLidarLost,
};

const char* ToString(DivergenceReason reason);

struct GuardVerdict {
  DivergenceReason reason = DivergenceReason::kNone;
  std::string detail;  // the offending value against its bound, for the log
  bool diverged() const { return reason != DivergenceReason::kNone; }
};

class DivergenceGuard {
 public:
  explicit DivergenceGuard(const GuardParams& params);

  // `predicted` is the IMU prediction the solve started from, `solved` its result.
  GuardVerdict Check(const NavState& predicted, const NavState& solved, bool solver_ok);
  // Physical bounds alone (for a state with no solve to compare against).
  GuardVerdict CheckBounds(const NavState& state) const;
  void Reset() { solver_failures_ = 0; }

 private:
  GuardParams params_;
  int solver_failures_ = 0;
};

}  // namespace ealio::lio
