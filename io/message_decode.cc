#include "io/message_decode.h"

#include <cstring>

#include <geometry_msgs/PoseStamped.h>
#include <livox_ros_driver/CustomMsg.h>
#include <nav_msgs/Odometry.h>
#include <ros/serialization.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

#include "io/io_error.h"

namespace ealio::io {
namespace {

// Walks the serialized layout just far enough to check that every array fits in the
// message, so that corrupt lengths raise an error instead of a huge allocation.
class Cursor {
 public:
  Cursor(const std::vector<std::uint8_t>& b, const std::string& what) : b_(b), what_(what) {}
  std::uint32_t U32() {
    Need(4);
    std::uint32_t v;
    std::memcpy(&v, b_.data() + pos_, 4);
    pos_ += 4;
    return v;
  }
  void Skip(std::uint64_t n) {
    Need(n);
    pos_ += n;
  }
  void SkipString() { Skip(U32()); }
  void SkipHeader() {
    Skip(12);  // seq, stamp
    SkipString();
  }
  void Need(std::uint64_t n) const {
    if (n > b_.size() - pos_) {
      throw IoError(IoErrorCode::kCorrupt, what_ + ": message is shorter than its content");
    }
  }

 private:
  const std::vector<std::uint8_t>& b_;
  const std::string& what_;
  size_t pos_ = 0;
};

void CheckLivoxLayout(const std::vector<std::uint8_t>& b, const std::string& what) {
  Cursor c(b, what);
  c.SkipHeader();
  c.Skip(8 + 4 + 1 + 3);                             // timebase, point_num, lidar_id, rsvd
  c.Need(static_cast<std::uint64_t>(c.U32()) * 19);  // 19 serialized bytes per CustomPoint
}

void CheckCloudLayout(const std::vector<std::uint8_t>& b, const std::string& what) {
  Cursor c(b, what);
  c.SkipHeader();
  c.Skip(8);  // height, width
  const std::uint32_t fields = c.U32();
  c.Need(static_cast<std::uint64_t>(fields) * 13);  // name length, offset, datatype, count
  for (std::uint32_t i = 0; i < fields; ++i) {
    c.SkipString();
    c.Skip(9);
  }
  c.Skip(9);  // is_bigendian, point_step, row_step
  c.Need(c.U32());
}

template <typename M>
M Deserialize(std::vector<std::uint8_t>& bytes, const std::string& what) {
  // An empty vector's data() may be null, and ROS's stream advances it before it checks the
  // length: undefined behaviour instead of its "buffer overrun" error.
  if (bytes.empty()) throw IoError(IoErrorCode::kCorrupt, what + ": empty message");
  M msg;
  try {
    ros::serialization::IStream s(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
    ros::serialization::deserialize(s, msg);
  } catch (const std::exception& e) {
    throw IoError(IoErrorCode::kCorrupt, what + ": message does not deserialize: " + e.what());
  }
  return msg;
}

Eigen::Vector3d ToEigen(const geometry_msgs::Vector3& v) { return {v.x, v.y, v.z}; }

}  // namespace

const char* DataTypeName(MessageType type) {
  using namespace ros::message_traits;
  switch (type) {
    case MessageType::kImu:
      return DataType<sensor_msgs::Imu>::value();
    case MessageType::kPointCloud2:
      return DataType<sensor_msgs::PointCloud2>::value();
    case MessageType::kLivoxCustom:
      return DataType<livox_ros_driver::CustomMsg>::value();
    case MessageType::kPoseStamped:
      return DataType<geometry_msgs::PoseStamped>::value();
    case MessageType::kOdometry:
      return DataType<nav_msgs::Odometry>::value();
  }
  return "";
}

const char* Md5Sum(MessageType type) {
  using namespace ros::message_traits;
  switch (type) {
    case MessageType::kImu:
      return MD5Sum<sensor_msgs::Imu>::value();
    case MessageType::kPointCloud2:
      return MD5Sum<sensor_msgs::PointCloud2>::value();
    case MessageType::kLivoxCustom:
      return MD5Sum<livox_ros_driver::CustomMsg>::value();
    case MessageType::kPoseStamped:
      return MD5Sum<geometry_msgs::PoseStamped>::value();
    case MessageType::kOdometry:
      return MD5Sum<nav_msgs::Odometry>::value();
  }
  return "";
}

bool CarriesType(MessageType type, const std::string& datatype, const std::string& md5sum) {
  if (md5sum != Md5Sum(type)) return false;
  return datatype == DataTypeName(type) ||
         (type == MessageType::kLivoxCustom && datatype == "livox_ros_driver2/CustomMsg");
}

ImuSample DecodeImu(std::vector<std::uint8_t>& bytes, double acc_scale, const std::string& what) {
  const auto msg = Deserialize<sensor_msgs::Imu>(bytes, what);
  ImuSample s;
  s.time = msg.header.stamp.toSec();
  s.acc = ToEigen(msg.linear_acceleration) * acc_scale;
  s.gyro = ToEigen(msg.angular_velocity);
  return s;
}

StampedPose DecodePose(std::vector<std::uint8_t>& bytes, const std::string& what) {
  const auto msg = Deserialize<geometry_msgs::PoseStamped>(bytes, what);
  StampedPose p;
  p.time = msg.header.stamp.toSec();
  p.p = Eigen::Vector3d(msg.pose.position.x, msg.pose.position.y, msg.pose.position.z);
  const auto& q = msg.pose.orientation;
  p.q = Eigen::Quaterniond(q.w, q.x, q.y, q.z);
  if (!(p.q.norm() > 1e-6)) {
    throw IoError(IoErrorCode::kBadMessage, what + ": pose has a zero quaternion");
  }
  p.q.normalize();
  return p;
}

RawCloud DecodePointCloud2(std::vector<std::uint8_t>& bytes, const std::string& what) {
  CheckCloudLayout(bytes, what);
  auto msg = Deserialize<sensor_msgs::PointCloud2>(bytes, what);
  RawCloud c;
  c.stamp = msg.header.stamp.toSec();
  c.frame_id = msg.header.frame_id;
  c.height = msg.height;
  c.width = msg.width;
  for (const auto& f : msg.fields) {
    c.fields.push_back(CloudField{f.name, f.offset, static_cast<FieldType>(f.datatype), f.count});
  }
  c.is_bigendian = msg.is_bigendian;
  c.point_step = msg.point_step;
  c.row_step = msg.row_step;
  c.data = std::move(msg.data);
  c.is_dense = msg.is_dense;
  return c;
}

LivoxCloud DecodeLivox(std::vector<std::uint8_t>& bytes, const std::string& what) {
  CheckLivoxLayout(bytes, what);
  const auto msg = Deserialize<livox_ros_driver::CustomMsg>(bytes, what);
  LivoxCloud c;
  c.stamp = msg.header.stamp.toSec();
  c.frame_id = msg.header.frame_id;
  c.timebase = msg.timebase;
  c.point_num = msg.point_num;
  c.lidar_id = msg.lidar_id;
  c.points.resize(msg.points.size());
  for (size_t i = 0; i < msg.points.size(); ++i) {
    const auto& m = msg.points[i];
    c.points[i] = LivoxPoint{m.offset_time, m.x, m.y, m.z, m.reflectivity, m.tag, m.line};
  }
  return c;
}

}  // namespace ealio::io
