// Motion compensation of a scan: every point is moved to the IMU frame at the scan's end
// time by the IMU-propagated motion (forward propagation of the IMU, backward propagation of
// the points, as in the paper's Fig. 2 and FAST-LIO).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/parallel.h"
#include "core/preintegration.h"
#include "core/types.h"
#include "lio/constant_velocity.h"

namespace ealio::lio {

// The IMU poses between a start state and a later time, by preintegration.
class ImuPropagation {
 public:
  // Integrates `samples` from start.time to t_end (samples must cover the interval), under
  // GravityVector(noise.gravity) or the given world gravity.
  ImuPropagation(const NavState& start, const std::vector<ImuSample>& samples, double t_end,
                 const ImuNoiseParams& noise);
  ImuPropagation(const NavState& start, const std::vector<ImuSample>& samples, double t_end,
                 const ImuNoiseParams& noise, const Eigen::Vector3d& gravity,
                 const AccNoiseShape& shape = {});

  const Preintegration& preintegration() const { return preintegration_; }
  // The predicted state at t_end.
  const NavState& end() const { return end_; }
  // T_world_imu at time t, interpolated between the integration steps (clamped to the range).
  Eigen::Isometry3d PoseAt(double t) const;

  // PoseAt for a run of times that mostly do not decrease (a scan's points): it walks on from
  // the last step instead of searching for it.
  class Cursor {
   public:
    explicit Cursor(const ImuPropagation& motion) : motion_(motion) {}
    void PoseAt(double t, Eigen::Matrix3d* R, Eigen::Vector3d* p);

   private:
    const ImuPropagation& motion_;
    std::size_t next_ = 0;  // index of the first pose later than the last time asked for
  };

 private:
  struct Stamped {
    double time;
    Eigen::Quaterniond q;
    Eigen::Vector3d p;
  };
  // The parts of the slerp from pose k to pose k + 1 that do not depend on the time, computed
  // once per step as Eigen's slerp computes them, so PoseAt gives its result (to rounding:
  // the sines of small angles are taken by their series).
  struct SlerpStep {
    bool linear = true;  // the rotations (nearly) coincide: interpolate linearly
    bool flip = false;   // the quaternions lie on opposite hemispheres
    double theta = 0.0;  // half the angle between the rotations
    double sin_theta = 0.0;
  };
  static SlerpStep MakeSlerpStep(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
  // The first pose later than t (or poses_.size()), searching from `from` on when it can.
  std::size_t NextPose(double t, std::size_t from) const;
  // The pose at t, given `next` = NextPose(t, ...).
  void Interpolate(double t, std::size_t next, Eigen::Matrix3d* R, Eigen::Vector3d* p) const;
  Preintegration preintegration_;
  std::vector<Stamped> poses_;
  std::vector<SlerpStep> steps_;  // steps_[k]: from poses_[k] to poses_[k + 1]
  NavState end_;
};

// Points of `scan` in the LiDAR frame at the scan's end time, given the IMU motion during the
// scan: p_end = T_lidar_imu * T_world_imu(t_end)^-1 * T_world_imu(t) * T_imu_lidar * p_lidar.
// Only the motion relative to the end pose matters, so errors of the absolute pose cancel.
// The points are shared among the threads of `pool` (none: the caller's alone), same results.
std::vector<Eigen::Vector3d> UndistortScan(const LidarScan& scan, const ImuPropagation& motion,
                                           const Eigen::Isometry3d& T_imu_lidar,
                                           ThreadPool* pool = nullptr);

// The same without an IMU: the IMU frame is taken to move at the model's twist through the
// scan, so a point at time t is moved by model.Motion(t - scan.time_end). A scan without
// per-point times (every point at time_end, as a deskewed cloud) is returned as it is.
std::vector<Eigen::Vector3d> UndistortScan(const LidarScan& scan,
                                           const ConstantVelocityModel& model,
                                           const Eigen::Isometry3d& T_imu_lidar,
                                           ThreadPool* pool = nullptr);

}  // namespace ealio::lio
