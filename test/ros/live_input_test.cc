// The live node's edge: serialized messages as a subscription hands them over, decoded as the
// bag reader decodes them, and bad ones (wrong type, truncated, off-clock stamps) refused one
// at a time with a warning that names them.
#include "ros/live_input.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/serialization.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include "io/message_decode.h"

namespace ealio::ros1 {
namespace {

template <typename M>
std::vector<std::uint8_t> Serialize(const M& msg) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(msg));
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, msg);
  return bytes;
}

std::vector<std::uint8_t> ImuBytes(double t, double acc_z) {
  sensor_msgs::Imu imu;
  imu.header.stamp = ros::Time(t);
  imu.linear_acceleration.z = acc_z;
  imu.angular_velocity.x = 0.25;
  return Serialize(imu);
}

// Three points 0, 0.05 and 0.1 s after `t`, in the Velodyne layout (float32 "time").
std::vector<std::uint8_t> CloudBytes(double t) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.stamp = ros::Time(t);
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2Fields(
      4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
      sensor_msgs::PointField::FLOAT32, "time", 1, sensor_msgs::PointField::FLOAT32);
  modifier.resize(3);
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), time(cloud, "time");
  for (int i = 0; i < 3; ++i, ++x, ++time) {
    *x = 5.0f + i;
    *time = 0.05f * i;
  }
  return Serialize(cloud);
}

io::BagReaderParams Params() {
  io::BagReaderParams p;
  p.lidar_topic = "/points";
  p.lidar_format = io::LidarFormat::kPointCloud2;
  p.imu_topic = "/imu";
  p.imu_acc_scale = io::kStandardGravity;
  return p;
}

const char* kImuType = "sensor_msgs/Imu";

bool ConvertImu(LiveInput* input, double t, std::vector<std::uint8_t> bytes, io::BagMessage* msg) {
  return input->Convert("/imu", kImuType, io::Md5Sum(io::MessageType::kImu), t, &bytes, msg);
}

TEST(LiveInput, DecodesAnImuSampleAsTheBagReaderDoes) {
  LiveInput input(Params());
  io::BagMessage msg;
  ASSERT_TRUE(ConvertImu(&input, 100.2, ImuBytes(100.0, 1.0), &msg));
  EXPECT_EQ(msg.kind, io::BagMessageKind::kImu);
  EXPECT_EQ(msg.topic, "/imu");
  EXPECT_DOUBLE_EQ(msg.imu.time, 100.0);
  EXPECT_DOUBLE_EQ(msg.imu.acc.z(), io::kStandardGravity);  // the config's unit, g
  EXPECT_DOUBLE_EQ(msg.imu.gyro.x(), 0.25);
  EXPECT_EQ(input.stats().imu, 1u);
  EXPECT_TRUE(input.TakeWarnings().empty());
}

TEST(LiveInput, ShiftsScansByTheLidarTimeOffset) {
  io::BagReaderParams params = Params();
  params.lidar_time_offset = 0.5;
  LiveInput input(params);
  std::vector<std::uint8_t> bytes = CloudBytes(50.0);
  io::BagMessage msg;
  ASSERT_TRUE(input.Convert("/points", "sensor_msgs/PointCloud2",
                            io::Md5Sum(io::MessageType::kPointCloud2), 50.2, &bytes, &msg));
  EXPECT_EQ(msg.kind, io::BagMessageKind::kLidar);
  ASSERT_EQ(msg.scan.points.size(), 3u);
  EXPECT_NEAR(msg.scan.time_begin, 50.5, 1e-6);
  EXPECT_NEAR(msg.scan.time_end, 50.6, 1e-6);
  EXPECT_NEAR(msg.scan.points[1].time, 50.55, 1e-6);
  EXPECT_EQ(input.stats().scans, 1u);
}

TEST(LiveInput, AWrongTypeIsNamedOnceAndItsMessagesIgnored) {
  LiveInput input(Params());
  io::BagMessage msg;
  for (int i = 0; i < 3; ++i) {
    std::vector<std::uint8_t> bytes = ImuBytes(1.0 + i, 1.0);
    EXPECT_FALSE(input.Convert("/imu", "geometry_msgs/PoseStamped",
                               io::Md5Sum(io::MessageType::kPoseStamped), 1.0 + i, &bytes, &msg));
  }
  const std::vector<std::string> warnings = input.TakeWarnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("topic /imu has type geometry_msgs/PoseStamped"), std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[0].find("expected sensor_msgs/Imu"), std::string::npos) << warnings[0];
  EXPECT_EQ(input.stats().messages_skipped, 3u);
}

TEST(LiveInput, ATruncatedMessageCostsThatMessageAlone) {
  LiveInput input(Params());
  io::BagMessage msg;
  std::vector<std::uint8_t> cut = ImuBytes(1.0, 1.0);
  cut.resize(cut.size() / 2);
  EXPECT_FALSE(ConvertImu(&input, 1.0, cut, &msg));
  const std::vector<std::string> warnings = input.TakeWarnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("topic /imu received at t=1"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("message skipped"), std::string::npos) << warnings[0];
  EXPECT_TRUE(ConvertImu(&input, 1.01, ImuBytes(1.01, 1.0), &msg));
  EXPECT_EQ(input.stats().messages_skipped, 1u);
}

TEST(LiveInput, AnUnconfiguredTopicIsRefused) {
  LiveInput input(Params());
  std::vector<std::uint8_t> bytes = ImuBytes(1.0, 1.0);
  io::BagMessage msg;
  EXPECT_FALSE(
      input.Convert("/other", kImuType, io::Md5Sum(io::MessageType::kImu), 1.0, &bytes, &msg));
  const std::vector<std::string> warnings = input.TakeWarnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("/other"), std::string::npos);
}

TEST(LiveInput, AStampOffItsTopicsClockIsDroppedAlone) {
  LiveInput input(Params());
  io::BagMessage msg;
  EXPECT_TRUE(ConvertImu(&input, 10.00, ImuBytes(10.00, 1.0), &msg));
  EXPECT_FALSE(ConvertImu(&input, 10.01, ImuBytes(5000.0, 1.0), &msg));  // a damaged stamp
  EXPECT_TRUE(ConvertImu(&input, 10.02, ImuBytes(10.02, 1.0), &msg));
  EXPECT_DOUBLE_EQ(msg.imu.time, 10.02);
  const std::vector<std::string> warnings = input.TakeWarnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("message dropped"), std::string::npos) << warnings[0];
  EXPECT_EQ(input.stats().stamps_dropped, 1u);
  EXPECT_EQ(input.stats().imu, 2u);
}

}  // namespace
}  // namespace ealio::ros1
