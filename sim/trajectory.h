// The ground-truth motion of the body (IMU) frame of a wheeled robot, or of a handheld rig:
// a closed C2 path in the plane driven with a smooth speed profile after a static start and
// through optional stops, slowing for turns the platform could not take at speed,
// height and attitude following the smooth terrain, plus seeded vibration (wheeled) or
// sway and bob (handheld). Written once on a templated scalar: Pose() evaluates it in
// doubles for the LiDAR rays, Kinematics() with jets for exact IMU measurements.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/path_spline.h"
#include "sim/platform_limits.h"
#include "sim/sim_error.h"
#include "sim/terrain.h"

namespace ealio::sim {

// A pause on the way: the platform slows to rest at `at`, stays exactly still for
// `duration` and speeds up again, each ramp the start's smootherstep over accel_duration.
struct StopParams {
  double at = 0.0;        // m along the path, measured as start_distance; the first pass
  double duration = 0.0;  // s at rest
};

// The times (s from the start of the sequence) of one stop, as the trajectory drives it.
struct StopWindow {
  double decel_begin = 0.0, rest_begin = 0.0, rest_end = 0.0, accel_end = 0.0;
};

struct TrajectoryParams {
  std::vector<Eigen::Vector2d> waypoints;  // closed loop, driven in the listed order
  double cruise_speed = 1.0;               // m/s
  double speed_variation = 0.3;            // the speed dips to (1 - this) * cruise
  double speed_period = 25.0;              // s, of the speed variation
  double static_duration = 3.0;            // s at rest at the start (IMU initialisation)
  double accel_duration = 4.0;             // s of the smooth start
  double start_distance = 0.0;             // m along the path where the robot stands
  double mount_height = 0.8;               // m, IMU above the smooth terrain
  MotionStyle style = MotionStyle::kWheeled;
  double vibration_height = 0.002;  // m, amplitude of the wheeled vertical vibration
  double vibration_angle = 0.15;    // deg, amplitude of the wheeled pitch/roll vibration
  double sway_angle = 8.0;          // deg, amplitude of the handheld rotations
  double bob_height = 0.03;         // m, amplitude of the handheld walking bob
  std::vector<StopParams> stops;    // in path order; none: the plain speed profile
  double horizon = 3600.0;          // s from the start over which turns are slowed for; beyond it
                                    // the speed profile runs on unslowed
};

// The state of the body frame at one time, with exact derivatives.
struct Kinematics {
  double time = 0.0;
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  // angular velocity, body frame
  Eigen::Vector3d alpha_body = Eigen::Vector3d::Zero();  // its time derivative, body frame
};

// The driven motion at one time: the path at the speed profile, without vibration or sway.
struct DrivenState {
  double distance = 0.0, speed = 0.0;
  double acceleration = 0.0, jerk = 0.0;  // along the path
  double curvature = 0.0;                 // 1/m, of the path, positive to the left
  double yaw_rate = 0.0, yaw_acceleration = 0.0, lateral_acceleration = 0.0;
};

// The reason in a Trajectory's SimError without its "trajectory: " prefix, for a caller that
// names the trajectory itself (the scene file and the trajectory's key).
std::string TrajectoryErrorReason(const SimError& e);

class Trajectory {
 public:
  // Throws SimError on invalid parameters (a stop past the path's end, during the start's
  // ramp, or overlapping the previous stop's ramps) and on a path the platform cannot drive
  // (a turn tighter than its minimum radius, a cruise speed above its top speed); `seed`
  // draws the vibration phases. Where the profile's speed would break a limit of
  // LimitsFor(style) on a turn, the platform slows for it (see PlanTurns).
  Trajectory(const TrajectoryParams& params, const TerrainParams& terrain, std::uint64_t seed);

  // T_world_body at time t (seconds from the start of the sequence).
  Eigen::Isometry3d Pose(double t) const;
  Kinematics Evaluate(double t) const;
  // Distance driven by time t.
  double Distance(double t) const;
  const TrajectoryParams& params() const { return params_; }
  double path_length() const { return path_.length(); }
  // When each stop of params().stops slows, rests and is back to the speed profile.
  std::vector<StopWindow> StopWindows() const;
  DrivenState Driven(double t) const;
  const PlatformLimits& limits() const { return limits_; }
  double min_turn_radius() const { return min_turn_radius_; }
  // How many times the platform begins to slow for a turn before `until` (s).
  int SlowedTurns(double until) const;

 private:
  struct Wave {
    double amplitude, omega, phase;
  };
  // A stop in the time of the stop-free profile: `tau` is when that profile reaches the
  // stop's distance, `begin` the real time the deceleration starts.
  struct StopPlan {
    double tau, begin, duration;
  };
  // A stretch of the profile's clock that runs slow, at 1 / (1 + c) of its rate between b0
  // and b1 (so the platform drives at that fraction of the profile's speed), the rate
  // easing down from a and back by e with the start's smootherstep.
  struct TurnZone {
    double a, b0, b1, e, c;
    double speed;  // the profile's fastest over [b0, b1]
    double delay;  // the time the zones before this one added
  };
  double YawDisturbanceBound() const;
  void CheckTurnRadius(const std::vector<PathSpline::Sample>& samples);
  void PlanTurns(const std::vector<PathSpline::Sample>& samples, double ramp_scale);
  void AddZone(TurnZone zone, double ramp_scale);
  bool TurnsKeepLimits() const;
  double RampLength(double c, double speed, double ramp_scale) const;
  // The clock with the turns' slowing (u) from the profile's (tau), and back: inside a
  // zone `zone` is set, outside it tau = u - *offset.
  double UOfTau(double tau) const;
  double TauOfU(double u, const TurnZone** zone, double* offset) const;
  template <typename T>
  void TurnWarpT(const T& u, T* tau, T* rate) const;
  DrivenState DrivenFrom(const std::function<Jet2(double)>& distance, double t) const;
  void PlanStops();
  double ProfileTimeAt(double driven) const;  // when the stop-free profile has driven this
  template <typename T>
  T DistanceT(const T& t) const;
  template <typename T>
  T SpeedT(const T& t) const;
  // The stop-free profile: smootherstep start, then cruise with its slow variation.
  template <typename T>
  T ProfileDistanceT(const T& t) const;
  template <typename T>
  T ProfileSpeedT(const T& t) const;
  // Real time t to profile time tau and its rate dtau/dt (1 between stops, 0 at rest).
  template <typename T>
  void WarpT(const T& t, T* tau, T* rate) const;
  template <typename T>
  void Evaluate(const T& t, T p[3], T euler[3]) const;  // euler = yaw, pitch, roll (ZYX)
  template <typename T>
  T Waves(const std::vector<Wave>& waves, const T& t) const;

  TrajectoryParams params_;
  TerrainParams terrain_;
  PathSpline path_;
  std::vector<Wave> wave_z_, wave_yaw_, wave_pitch_, wave_roll_;
  std::vector<StopPlan> stop_plans_;
  PlatformLimits limits_;
  double min_turn_radius_ = 0.0;
  double yaw_budget_ = 0.0;  // of the path: the yaw-rate limit less the sway's share
  std::vector<TurnZone> zones_;
};

}  // namespace ealio::sim
