// A summary of a bag like `rosbag info` (or `ros2 bag info` for a rosbag2), plus LiDAR
// statistics (points per scan, span of the per-point times), read in one streaming pass.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ealio::io {

struct TopicInfo {
  std::string topic;
  std::string type;           // as the bag names it: sensor_msgs/Imu, sensor_msgs/msg/Imu
  std::string serialization;  // rosbag2: "cdr"; empty for ROS1
  std::uint64_t count = 0;
  double first = 0.0;  // record times, seconds
  double last = 0.0;
  // LiDAR topics (CustomMsg, PointCloud2) only.
  bool lidar = false;
  std::uint64_t points_min = 0;
  std::uint64_t points_max = 0;
  double points_mean = 0.0;
  double span_min = 0.0;  // per-point time span within a scan, seconds
  double span_max = 0.0;
  std::uint64_t scans_without_point_time = 0;
  // PointCloud2 only, from its first message: "x:float32 y:float32 ... t:uint32", and the
  // input.point_time that `auto` resolves to with the field it reads ("ouster (t)"), or
  // "none" when the cloud has no known time field.
  std::string fields;
  std::string auto_point_time;
};

struct BagInfo {
  std::string path;
  std::string format;            // "ROS1 bag 2.0", "rosbag2 sqlite3", "rosbag2 mcap"
  std::uint64_t size_bytes = 0;  // of all of a rosbag2's storage files
  bool indexed = true;
  double begin = 0.0;
  double end = 0.0;
  std::uint64_t messages = 0;
  std::vector<TopicInfo> topics;  // sorted by name
};

// Throws IoError like BagReader for a bad bag (after reading what precedes the damage).
BagInfo ReadBagInfo(const std::string& path);

}  // namespace ealio::io
