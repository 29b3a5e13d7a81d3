// The measurement and state types every module of ealio shares.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ealio {

// One IMU sample in the IMU (body) frame. Acceleration is specific force in m/s^2
// (io/ converts from g where a sensor reports g), angular velocity in rad/s.
struct ImuSample {
  double time = 0.0;  // seconds
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
};

// One LiDAR return in the LiDAR frame, with the absolute time it was measured.
struct LidarPoint {
  Eigen::Vector3f p_lidar = Eigen::Vector3f::Zero();
  double time = 0.0;       // seconds, absolute
  float intensity = 0.0f;  // reflectivity or intensity as the sensor reports it
  std::uint8_t tag = 0;    // Livox tag byte (return number, noise flags); 0 elsewhere
  std::uint8_t line = 0;   // laser line or ring index
};

// One LiDAR frame. `time_begin`/`time_end` bound the per-point times; the pipeline
// undistorts every point to `time_end`.
struct LidarScan {
  double time_begin = 0.0;
  double time_end = 0.0;
  std::vector<LidarPoint> points;
};

// A time-stamped rigid transform (ground truth, trajectory files).
struct StampedPose {
  double time = 0.0;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();

  // The transform (q normalised).
  Eigen::Isometry3d Transform() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = p;
    return T;
  }
};

// The navigation state of the paper's Sec. III-A: X = [R, p, v, b_a, b_g] of the IMU in
// the world (gravity-aligned) frame.
struct NavState {
  double time = 0.0;
  Eigen::Quaterniond q_world_imu = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_acc = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_gyro = Eigen::Vector3d::Zero();

  // T_world_imu.
  Eigen::Isometry3d Pose() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q_world_imu.toRotationMatrix();
    T.translation() = p_world_imu;
    return T;
  }
};

}  // namespace ealio
