// The node's outputs: frames, the twist in the body frame, the covariance from the solve's own
// uncertainty (or the documented fallback), the registered scan in the world.
#include "ros/ros_messages.h"

#include <cmath>

#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

namespace ealio::ros1 {
namespace {

lio::Estimate TurnedEstimate() {
  lio::Estimate e;
  e.time = 12.5;
  e.lidar_used = true;
  e.state.q_world_imu = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  e.state.p_world_imu = Eigen::Vector3d(1, 2, 3);
  e.state.v_world = Eigen::Vector3d(0, 2, 0);  // along the body's x after the turn
  e.state.bias_gyro = Eigen::Vector3d(0, 0, 0.01);
  return e;
}

TEST(RosMessages, OdometryHasTheFramesAndTheTwistInTheBody) {
  const lio::Estimate e = TurnedEstimate();
  const nav_msgs::Odometry odom =
      ToOdometry(e, Eigen::Vector3d(0, 0, 0.11), Frames{"map", "base"}, Uncertainty{});
  EXPECT_EQ(odom.header.frame_id, "map");
  EXPECT_EQ(odom.child_frame_id, "base");
  EXPECT_DOUBLE_EQ(odom.header.stamp.toSec(), 12.5);
  EXPECT_DOUBLE_EQ(odom.pose.pose.position.y, 2.0);
  EXPECT_NEAR(odom.pose.pose.orientation.z, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(odom.twist.twist.linear.x, 2.0, 1e-12);
  EXPECT_NEAR(odom.twist.twist.linear.y, 0.0, 1e-12);
  EXPECT_NEAR(odom.twist.twist.angular.z, 0.1, 1e-12);  // the gyro less its bias
}

TEST(RosMessages, PoseCovarianceFromTheSolveElseTheFallback) {
  lio::Estimate e = TurnedEstimate();
  const Uncertainty u;
  nav_msgs::Odometry odom = ToOdometry(e, Eigen::Vector3d::Zero(), Frames{}, u);
  EXPECT_DOUBLE_EQ(odom.pose.covariance[0], u.position_variance);  // no assessment
  EXPECT_DOUBLE_EQ(odom.pose.covariance[35], u.rotation_variance);
  e.has_degeneracy = true;
  e.degeneracy.assessment.sigma_translation = 0.02;
  e.degeneracy.assessment.sigma_rotation = 0.001;
  odom = ToOdometry(e, Eigen::Vector3d::Zero(), Frames{}, u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(odom.pose.covariance[i * 7], 0.02 * 0.02);
    EXPECT_DOUBLE_EQ(odom.pose.covariance[(i + 3) * 7], 0.001 * 0.001);
  }
  EXPECT_DOUBLE_EQ(odom.pose.covariance[1], 0.0);
  EXPECT_DOUBLE_EQ(odom.twist.covariance[0], u.linear_velocity_variance);
}

TEST(RosMessages, TransformMatchesThePose) {
  const lio::Estimate e = TurnedEstimate();
  const geometry_msgs::TransformStamped tf = ToTransform(e, Frames{});
  const geometry_msgs::PoseStamped pose = ToPoseStamped(e, Frames{});
  EXPECT_EQ(tf.header.frame_id, "world");
  EXPECT_EQ(tf.child_frame_id, "imu");
  EXPECT_DOUBLE_EQ(tf.transform.translation.x, pose.pose.position.x);
  EXPECT_DOUBLE_EQ(tf.transform.rotation.w, pose.pose.orientation.w);
}

TEST(RosMessages, RegisteredScanIsInTheWorld) {
  lio::Estimate e = TurnedEstimate();
  e.points_imu = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1)};
  const sensor_msgs::PointCloud2 cloud = ToWorldCloud(e, Frames{});
  ASSERT_EQ(cloud.width * cloud.height, 2u);
  EXPECT_EQ(cloud.header.frame_id, "world");
  sensor_msgs::PointCloud2ConstIterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  EXPECT_NEAR(*x, 1.0, 1e-6);  // the body's x is the world's y after the turn
  EXPECT_NEAR(*y, 3.0, 1e-6);
  ++x, ++y, ++z;
  EXPECT_NEAR(*z, 4.0, 1e-6);
}

TEST(RosMessages, DiagnosticsSayGatedAndIMUOnly) {
  lio::Estimate e = TurnedEstimate();
  e.has_degeneracy = true;
  e.degeneracy.gated = true;
  e.degeneracy.assessment.s_deg = 0.25;
  diagnostic_msgs::DiagnosticArray d = ToDiagnostics(e);
  ASSERT_EQ(d.status.size(), 1u);
  EXPECT_EQ(d.status[0].level, diagnostic_msgs::DiagnosticStatus::WARN);
  ASSERT_FALSE(d.status[0].values.empty());
  EXPECT_EQ(d.status[0].values[0].key, "s_deg");
  EXPECT_EQ(d.status[0].values[0].value, "0.25");
  e.lidar_used = false;
  e.has_degeneracy = false;
  d = ToDiagnostics(e);
  EXPECT_EQ(d.status[0].level, diagnostic_msgs::DiagnosticStatus::ERROR);
}

}  // namespace
}  // namespace ealio::ros1
