// The node's outputs as ROS1 messages: an Estimate as nav_msgs/Odometry, a path pose and the
// world -> IMU transform; points as sensor_msgs/PointCloud2; the degeneracy assessment as
// diagnostic_msgs/DiagnosticArray.
#pragma once

#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/PointCloud2.h>
#include <Eigen/Core>

#include "lio/odometry.h"
#include "mapping/voxel_map.h"

namespace ealio::ros1 {

struct Frames {
  std::string world = "world";  // the odometry's fixed frame
  std::string body = "imu";     // the IMU frame the estimate is of
};

// The variances an Estimate without its own uncertainty is published with (a scan the LiDAR
// did not constrain: the IMU carried it, so its pose is only loosely known), and those of the
// twist, which the estimator does not give.
struct Uncertainty {
  double position_variance = 1.0;           // m^2, each axis
  double rotation_variance = 0.01;          // rad^2, each axis
  double linear_velocity_variance = 0.01;   // (m/s)^2, each axis
  double angular_velocity_variance = 1e-4;  // (rad/s)^2, each axis
};

// nav_msgs/Odometry of `e`: header.frame_id the world, child_frame_id the body, stamped at the
// scan's end. The twist is in the body frame (as the message defines it): the velocity
// rotated into it, and `gyro_imu` (the newest IMU sample's angular rate) less the gyroscope
// bias. The pose covariance is isotropic per block, from the solve's own H^-1: its worst
// translation and rotation standard deviations squared (sigma_t_m and sigma_r_deg of
// scans.csv), so it never claims more certainty than the weakest direction has; a scan
// without them gets the `u` variances.
nav_msgs::Odometry ToOdometry(const lio::Estimate& e, const Eigen::Vector3d& gyro_imu,
                              const Frames& frames, const Uncertainty& u);

geometry_msgs::PoseStamped ToPoseStamped(const lio::Estimate& e, const Frames& frames);
geometry_msgs::TransformStamped ToTransform(const lio::Estimate& e, const Frames& frames);

// The registered scan, e.points_imu moved into the world: x y z float32.
sensor_msgs::PointCloud2 ToWorldCloud(const lio::Estimate& e, const Frames& frames);

// Every point of `map`: x y z and intensity = its voxel's confidence q_v, float32.
sensor_msgs::PointCloud2 ToMapCloud(const mapping::VoxelMap& map, double time,
                                    const std::string& frame);

// One status "ealio: degeneracy" per scan: level OK, WARN when the scan was gated out of the
// map, ERROR when the LiDAR did not constrain it; its values are the scores of the paper
// (s_deg, s_struct, s_angle, s_r, s_t, kappa_r, kappa_t), sigma_t_m, sigma_r_deg, gated,
// forced_insert, lidar_used, map_voxels and points (downsampled).
diagnostic_msgs::DiagnosticArray ToDiagnostics(const lio::Estimate& e);

}  // namespace ealio::ros1
