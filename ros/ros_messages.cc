#include "ros/ros_messages.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include <sensor_msgs/point_cloud2_iterator.h>

namespace ealio::ros1 {
namespace {

void Fill(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, geometry_msgs::Pose* pose) {
  pose->position.x = p.x();
  pose->position.y = p.y();
  pose->position.z = p.z();
  pose->orientation.x = q.x();
  pose->orientation.y = q.y();
  pose->orientation.z = q.z();
  pose->orientation.w = q.w();
}

// A row-major 6x6 covariance with `a` on the first three diagonal entries, `b` on the last.
void Diagonal(double a, double b, boost::array<double, 36>* cov) {
  cov->fill(0.0);
  for (int i = 0; i < 3; ++i) {
    (*cov)[i * 7] = a;
    (*cov)[(i + 3) * 7] = b;
  }
}

// An unorganised cloud of `count` points, float32 x y z and, unless null, a fourth field.
sensor_msgs::PointCloud2 EmptyCloud(double time, const std::string& frame, const char* fourth,
                                    std::size_t count) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.stamp = ros::Time(time);
  cloud.header.frame_id = frame;
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  constexpr int kFloat = sensor_msgs::PointField::FLOAT32;
  if (fourth == nullptr) {
    modifier.setPointCloud2Fields(3, "x", 1, kFloat, "y", 1, kFloat, "z", 1, kFloat);
  } else {
    modifier.setPointCloud2Fields(4, "x", 1, kFloat, "y", 1, kFloat, "z", 1, kFloat, fourth, 1,
                                  kFloat);
  }
  modifier.resize(count);
  cloud.is_dense = true;
  return cloud;
}

void Put(float* row, const Eigen::Vector3f& p) { std::memcpy(row, p.data(), 3 * sizeof(float)); }

diagnostic_msgs::KeyValue Value(const std::string& key, double value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", value);
  kv.value = text;
  return kv;
}

}  // namespace

nav_msgs::Odometry ToOdometry(const lio::Estimate& e, const Eigen::Vector3d& gyro_imu,
                              const Frames& frames, const Uncertainty& u) {
  nav_msgs::Odometry odom;
  odom.header.stamp = ros::Time(e.time);
  odom.header.frame_id = frames.world;
  odom.child_frame_id = frames.body;
  Fill(e.state.p_world_imu, e.state.q_world_imu, &odom.pose.pose);
  const double sigma_t = e.degeneracy.assessment.sigma_translation;
  const double sigma_r = e.degeneracy.assessment.sigma_rotation;
  if (e.has_degeneracy && std::isfinite(sigma_t) && std::isfinite(sigma_r)) {
    Diagonal(sigma_t * sigma_t, sigma_r * sigma_r, &odom.pose.covariance);
  } else {
    Diagonal(u.position_variance, u.rotation_variance, &odom.pose.covariance);
  }
  const Eigen::Vector3d v_imu = e.state.q_world_imu.conjugate() * e.state.v_world;
  const Eigen::Vector3d w_imu = gyro_imu - e.state.bias_gyro;
  odom.twist.twist.linear.x = v_imu.x();
  odom.twist.twist.linear.y = v_imu.y();
  odom.twist.twist.linear.z = v_imu.z();
  odom.twist.twist.angular.x = w_imu.x();
  odom.twist.twist.angular.y = w_imu.y();
  odom.twist.twist.angular.z = w_imu.z();
  Diagonal(u.linear_velocity_variance, u.angular_velocity_variance, &odom.twist.covariance);
  return odom;
}

geometry_msgs::PoseStamped ToPoseStamped(const lio::Estimate& e, const Frames& frames) {
  geometry_msgs::PoseStamped pose;
  pose.header.stamp = ros::Time(e.time);
  pose.header.frame_id = frames.world;
  Fill(e.state.p_world_imu, e.state.q_world_imu, &pose.pose);
  return pose;
}

geometry_msgs::TransformStamped ToTransform(const lio::Estimate& e, const Frames& frames) {
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = ros::Time(e.time);
  tf.header.frame_id = frames.world;
  tf.child_frame_id = frames.body;
  const Eigen::Vector3d& p = e.state.p_world_imu;
  const Eigen::Quaterniond& q = e.state.q_world_imu;
  tf.transform.translation.x = p.x();
  tf.transform.translation.y = p.y();
  tf.transform.translation.z = p.z();
  tf.transform.rotation.x = q.x();
  tf.transform.rotation.y = q.y();
  tf.transform.rotation.z = q.z();
  tf.transform.rotation.w = q.w();
  return tf;
}

sensor_msgs::PointCloud2 ToWorldCloud(const lio::Estimate& e, const Frames& frames) {
  sensor_msgs::PointCloud2 cloud = EmptyCloud(e.time, frames.world, nullptr, e.points_imu.size());
  const Eigen::Matrix3d R = e.state.q_world_imu.toRotationMatrix();
  std::uint8_t* row = cloud.data.data();
  for (const Eigen::Vector3d& p_imu : e.points_imu) {
    Put(reinterpret_cast<float*>(row), (R * p_imu + e.state.p_world_imu).cast<float>());
    row += cloud.point_step;
  }
  return cloud;
}

sensor_msgs::PointCloud2 ToMapCloud(const mapping::VoxelMap& map, double time,
                                    const std::string& frame) {
  std::size_t count = 0;
  map.ForEachVoxel([&](const mapping::Voxel& v) { count += v.num_points; });
  sensor_msgs::PointCloud2 cloud = EmptyCloud(time, frame, "intensity", count);
  std::uint8_t* row = cloud.data.data();
  map.ForEachVoxel([&](const mapping::Voxel& v) {
    const float confidence = static_cast<float>(v.confidence);
    for (int i = 0; i < v.num_points; ++i) {
      float* xyzi = reinterpret_cast<float*>(row);
      Put(xyzi, v.Point(i).cast<float>());
      xyzi[3] = confidence;
      row += cloud.point_step;
    }
  });
  return cloud;
}

diagnostic_msgs::DiagnosticArray ToDiagnostics(const lio::Estimate& e) {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time(e.time);
  diagnostic_msgs::DiagnosticStatus status;
  status.name = "ealio: degeneracy";
  const degeneracy::DegeneracyAssessment& a = e.degeneracy.assessment;
  if (!e.lidar_used) {
    status.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    status.message = "IMU prediction only: the LiDAR did not constrain the scan";
  } else if (e.has_degeneracy && e.degeneracy.gated) {
    status.level = diagnostic_msgs::DiagnosticStatus::WARN;
    status.message = e.forced_insert ? "degenerate: gated, inserted anyway" : "degenerate: gated";
  } else {
    status.level = diagnostic_msgs::DiagnosticStatus::OK;
    status.message = "inserted";
  }
  if (e.has_degeneracy) {
    status.values = {Value("s_deg", a.s_deg),
                     Value("s_struct", a.s_struct),
                     Value("s_angle", a.s_angle.value_or(std::nan(""))),
                     Value("s_r", a.s_r),
                     Value("s_t", a.s_t),
                     Value("kappa_r", a.rotation.kappa),
                     Value("kappa_t", a.translation.kappa),
                     Value("sigma_t_m", a.sigma_translation),
                     Value("sigma_r_deg", a.sigma_rotation * 180.0 / M_PI),
                     Value("gated", e.degeneracy.gated)};
  }
  status.values.push_back(Value("forced_insert", e.forced_insert));
  status.values.push_back(Value("lidar_used", e.lidar_used));
  status.values.push_back(Value("map_voxels", static_cast<double>(e.map_voxels)));
  status.values.push_back(Value("points", e.points_downsampled));
  array.status.push_back(status);
  return array;
}

}  // namespace ealio::ros1
