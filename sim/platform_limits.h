// What a real platform can drive: per motion style, the limits that the simulator's driven
// motion keeps to, and the maxima a trajectory reaches, for meta.yaml and the checks.
//
// Which motion a limit applies to. The trajectory is the driven motion (the path at the
// speed profile) plus a disturbance: the wheeled style's chassis vibration, the handheld
// style's sway and walking bob. A real chassis vibrating at a few Hz has angular
// accelerations and jerks far above anything its drive commands (a 0.15 deg pitch tremor at
// 6 Hz alone is 4 rad/s^2), so those two are limits of the drive and apply to the driven
// motion only. The speed, the yaw rate and the horizontal (lateral and longitudinal)
// accelerations apply to the total motion, as the ground truth and the IMU show it: the
// disturbance is vertical and rotational, so the horizontal motion is the driven one, and
// the sway's share of the yaw rate is taken from the budget the path may use.
#pragma once

#include <string>

namespace ealio::sim {

class Trajectory;

enum class MotionStyle { kWheeled, kHandheld };

struct PlatformLimits {
  double speed = 0.0;                      // m/s, horizontal, total
  double yaw_rate = 0.0;                   // rad/s, about the vertical, total
  double yaw_acceleration = 0.0;           // rad/s^2, of the driven heading
  double lateral_acceleration = 0.0;       // m/s^2, horizontal, across the path
  double longitudinal_acceleration = 0.0;  // m/s^2, along the path
  double jerk = 0.0;                       // m/s^3, of the driven speed
  double min_turn_radius = 0.0;            // m, of the path
};

// The defaults of each style; see platform_limits.cc for where the numbers come from.
PlatformLimits LimitsFor(MotionStyle style);
const char* StyleName(MotionStyle style);  // "wheeled" or "handheld"

// The largest values a trajectory reaches over [0, duration], sampled every `step` s; the
// quantities as PlatformLimits defines them (total or driven), min_turn_radius the path's.
struct MotionMaxima {
  double speed = 0.0, yaw_rate = 0.0, yaw_acceleration = 0.0;
  double lateral_acceleration = 0.0, longitudinal_acceleration = 0.0;
  double horizontal_acceleration = 0.0;  // |total horizontal acceleration|
  double jerk = 0.0;
  double min_turn_radius = 0.0;
};
MotionMaxima MeasureMotion(const Trajectory& trajectory, double duration, double step = 0.01);

// "" when every maximum is within its limit, else which ones exceed it, with both values.
std::string ExceededLimits(const MotionMaxima& maxima, const PlatformLimits& limits);

}  // namespace ealio::sim
