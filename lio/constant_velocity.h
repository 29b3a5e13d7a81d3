// The LiDAR-only motion model (KISS-ICP's): without an IMU the body is taken to keep the twist
// of its last interval. It predicts each scan's pose, moves its points to the scan's end, and
// sets the motion prior that stands in for the IMU factor.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ealio::lio {

struct LidarOnlyParams {
  bool enabled = false;  // input.imu_topic: none
  // What the model leaves out: an acceleration of this size over a scan interval dt moves the
  // body about sigma * dt^2 from the prediction, which is the prior's standard deviation. The
  // defaults allow a walking or driving platform's starts, stops and turns.
  double acceleration_sigma = 2.0;          // m/s^2
  double angular_acceleration_sigma = 2.0;  // rad/s^2
  // Association and solve rounds per scan at most (they stop once a solve moves no point as
  // far as estimator.reassociation_distance): without the IMU's prediction a scan may start
  // farther from its pose than the IMU pipeline's rounds reach.
  int max_rounds = 10;
  // Each scan is first registered against a copy of the map this many times coarser
  // (lio/coarse_alignment.h), for a basin as wide as a 2 Hz guess needs; 1: off.
  double coarse_scale = 4.0;
};

class ConstantVelocityModel {
 public:
  // Forgets every pose: the next one starts the model, at rest.
  void Reset();
  // The registered pose of the body at `time` (after the previous one); the twist becomes the
  // motion since the previous pose.
  void Add(double time, const Eigen::Isometry3d& T_world_body);

  bool started() const { return time_.has_value(); }
  // Two poses seen: the twist is measured, not assumed zero.
  bool has_velocity() const { return has_velocity_; }
  double time() const { return *time_; }
  const Eigen::Isometry3d& pose() const { return pose_; }
  // The body at `time` given the twist (the last pose when the model has not started moving).
  Eigen::Isometry3d Predict(double time) const;
  // The body's motion over dt seconds at the twist, in its own frame: [Exp(w dt), v dt].
  Eigen::Isometry3d Motion(double dt) const;
  Eigen::Vector3d VelocityWorld() const { return pose_.linear() * v_body_; }

 private:
  std::optional<double> time_;
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  bool has_velocity_ = false;
  Eigen::Vector3d w_body_ = Eigen::Vector3d::Zero();  // rad/s
  Eigen::Vector3d v_body_ = Eigen::Vector3d::Zero();  // m/s, in the previous body frame
};

}  // namespace ealio::lio
