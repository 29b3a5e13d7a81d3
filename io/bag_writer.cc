#include "io/bag_writer.h"

#include <cmath>
#include <map>
#include <optional>

#include <geometry_msgs/PoseStamped.h>
#include <livox_ros_driver/CustomMsg.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include "io/cdr.h"
#include "io/io_error.h"
#include "io/message_decode.h"
#include "io/ros2_storage.h"

namespace ealio::io {

struct BagWriter::Impl {
  std::string path;
  rosbag::Bag bag;
  std::unique_ptr<Ros2StorageWriter> ros2;  // a rosbag2 instead of `bag`
  std::map<std::string, std::uint32_t> ros2_topics;
  bool open = false;
  std::map<std::string, std::uint32_t> seq;  // per-topic header.seq
  std::optional<double> next_record_time;    // RecordNextAt

  void OpenRos1(BagCompression compression, std::uint32_t chunk_bytes);

  ros::Time Stamp(double t) const {
    if (!(t > 0.0 && t < 4.0e9)) {
      throw IoError(IoErrorCode::kWriteFailed, "bag '" + path + "': time " + std::to_string(t) +
                                                   " s is outside ROS time (0, 4e9)");
    }
    ros::Time stamp;
    stamp.fromNSec(static_cast<std::uint64_t>(std::llround(t * 1e9)));
    return stamp;
  }

  std_msgs::Header Header(const std::string& topic, double t, const std::string& frame_id) {
    std_msgs::Header h;
    h.seq = seq[topic]++;
    h.stamp = Stamp(t);
    h.frame_id = frame_id;
    return h;
  }

  template <typename M>
  void Write(const std::string& topic, double t, const M& msg,
             const boost::shared_ptr<ros::M_string>& connection_header = nullptr) {
    if (!open) throw IoError(IoErrorCode::kWriteFailed, "bag '" + path + "' is closed");
    const ros::Time stamp = Stamp(next_record_time.value_or(t));
    next_record_time.reset();
    try {
      if (ros2) return WriteRos2(topic, stamp, msg);
      bag.write(topic, stamp, msg, connection_header);
    } catch (const std::exception& e) {
      throw IoError(IoErrorCode::kWriteFailed,
                    "bag '" + path + "': writing " + topic + " failed: " + e.what());
    }
  }

  // The ROS1 serialization of `msg`, converted to CDR under the topic's ROS2 type.
  template <typename M>
  void WriteRos2(const std::string& topic, const ros::Time& stamp, const M& msg) {
    MessageType type = MessageType::kImu;
    for (MessageType t : {MessageType::kImu, MessageType::kPointCloud2, MessageType::kLivoxCustom,
                          MessageType::kPoseStamped, MessageType::kOdometry}) {
      if (std::string(DataTypeName(t)) == ros::message_traits::DataType<M>::value()) type = t;
    }
    std::vector<std::uint8_t> ros1(ros::serialization::serializationLength(msg));
    ros::serialization::OStream s(ros1.data(), static_cast<std::uint32_t>(ros1.size()));
    ros::serialization::serialize(s, msg);
    auto it = ros2_topics.find(topic);
    if (it == ros2_topics.end()) {
      const auto id = static_cast<std::uint32_t>(ros2_topics.size() + 1);
      ros2->AddTopic(Ros2Topic{id, topic, Ros2TypeName(type), "cdr"}, Ros2MessageDefinition(type));
      it = ros2_topics.emplace(topic, id).first;
    }
    ros2->Write(it->second, stamp.toNSec(), Ros1ToCdr(type, ros1.data(), ros1.size()));
  }
};

namespace {

rosbag::compression::CompressionType ToRos(BagCompression c) {
  switch (c) {
    case BagCompression::kBz2:
      return rosbag::compression::BZ2;
    case BagCompression::kLz4:
      return rosbag::compression::LZ4;
    case BagCompression::kNone:
    case BagCompression::kZstd:
      break;
  }
  return rosbag::compression::Uncompressed;
}

geometry_msgs::Point ToPoint(const Eigen::Vector3d& p) {
  geometry_msgs::Point m;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  return m;
}

geometry_msgs::Quaternion ToQuaternion(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}

livox_ros_driver::CustomMsg ToRosMsg(const LivoxCloud& cloud, const std_msgs::Header& header) {
  livox_ros_driver::CustomMsg msg;
  msg.header = header;
  msg.timebase = cloud.timebase;
  msg.point_num = cloud.point_num;
  msg.lidar_id = cloud.lidar_id;
  msg.points.resize(cloud.points.size());
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const LivoxPoint& q = cloud.points[i];
    livox_ros_driver::CustomPoint& m = msg.points[i];
    m.offset_time = q.offset_time;
    m.x = q.x;
    m.y = q.y;
    m.z = q.z;
    m.reflectivity = q.reflectivity;
    m.tag = q.tag;
    m.line = q.line;
  }
  return msg;
}

sensor_msgs::PointCloud2 ToRosMsg(RawCloud&& cloud, const std_msgs::Header& header) {
  sensor_msgs::PointCloud2 msg;
  msg.header = header;
  msg.height = cloud.height;
  msg.width = cloud.width;
  for (const CloudField& f : cloud.fields) {
    sensor_msgs::PointField pf;
    pf.name = f.name;
    pf.offset = f.offset;
    pf.datatype = static_cast<std::uint8_t>(f.type);
    pf.count = f.count;
    msg.fields.push_back(pf);
  }
  msg.is_bigendian = cloud.is_bigendian;
  msg.point_step = cloud.point_step;
  msg.row_step = cloud.row_step;
  msg.data = std::move(cloud.data);
  msg.is_dense = cloud.is_dense;
  return msg;
}

geometry_msgs::Vector3 ToVector3(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

}  // namespace

bool ParseBagFormat(const std::string& name, BagFormat* format) {
  const std::map<std::string, BagFormat> names = {{"ros1", BagFormat::kRos1},
                                                  {"ros2-sqlite", BagFormat::kRos2Sqlite},
                                                  {"ros2-mcap", BagFormat::kRos2Mcap}};
  const auto it = names.find(name);
  if (it == names.end()) return false;
  *format = it->second;
  return true;
}

BagCompression DefaultCompression(BagFormat format) {
  switch (format) {
    case BagFormat::kRos2Sqlite:
      return BagCompression::kNone;
    case BagFormat::kRos2Mcap:
      return BagCompression::kZstd;
    case BagFormat::kRos1:
      break;
  }
  return BagCompression::kLz4;
}

BagWriter::BagWriter(const std::string& path, BagFormat format, BagCompression compression,
                     std::uint32_t chunk_bytes)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  if (format == BagFormat::kRos1) {
    impl_->OpenRos1(compression, chunk_bytes);
  } else if (format == BagFormat::kRos2Sqlite) {
    if (compression != BagCompression::kNone) {
      throw IoError(IoErrorCode::kWriteFailed,
                    "rosbag2 '" + path + "': the sqlite3 storage is written uncompressed");
    }
    impl_->ros2 = CreateSqliteBag(path);
  } else {
    impl_->ros2 = CreateMcapFile(path, compression, chunk_bytes);
  }
  impl_->open = true;
}

BagWriter::BagWriter(const std::string& path, BagCompression compression, std::uint32_t chunk_bytes)
    : BagWriter(path, BagFormat::kRos1, compression, chunk_bytes) {}

void BagWriter::Impl::OpenRos1(BagCompression compression, std::uint32_t chunk_bytes) {
  if (compression == BagCompression::kZstd) {
    throw IoError(IoErrorCode::kWriteFailed, "bag '" + path + "': ROS1 bags have no zstd chunks");
  }
  try {
    bag.open(path, rosbag::bagmode::Write);
    bag.setCompression(ToRos(compression));
    if (chunk_bytes > 0) bag.setChunkThreshold(chunk_bytes);
  } catch (const std::exception& e) {
    throw IoError(IoErrorCode::kWriteFailed,
                  "cannot create bag '" + path + "': " + std::string(e.what()));
  }
}

BagWriter::~BagWriter() {
  try {
    Close();
  } catch (const IoError&) {
    // A destructor must not throw; call Close() to see the error.
  }
}

void BagWriter::Close() {
  if (!impl_->open) return;
  impl_->open = false;
  if (impl_->ros2) {
    impl_->ros2->Close();
    return;
  }
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    throw IoError(IoErrorCode::kWriteFailed, "closing bag '" + impl_->path + "': " + e.what());
  }
}

const std::string& BagWriter::path() const { return impl_->path; }

void BagWriter::WriteLivox(const std::string& topic, const LidarScan& scan,
                           const std::string& frame_id) {
  const LivoxCloud cloud = EncodeLivoxCloud(scan, frame_id);
  impl_->Write(topic, std::max(scan.time_end, scan.time_begin),
               ToRosMsg(cloud, impl_->Header(topic, cloud.stamp, frame_id)));
}

void BagWriter::WriteLivoxCloud(const std::string& topic, const LivoxCloud& cloud) {
  impl_->Write(topic, cloud.stamp,
               ToRosMsg(cloud, impl_->Header(topic, cloud.stamp, cloud.frame_id)));
}

void BagWriter::WritePointCloud2(const std::string& topic, const LidarScan& scan,
                                 const std::string& frame_id) {
  RawCloud cloud = EncodeVelodyneCloud(scan, frame_id);
  const std_msgs::Header header = impl_->Header(topic, cloud.stamp, frame_id);
  impl_->Write(topic, std::max(scan.time_end, scan.time_begin), ToRosMsg(std::move(cloud), header));
}

void BagWriter::WriteCloud(const std::string& topic, const RawCloud& cloud) {
  const std_msgs::Header header = impl_->Header(topic, cloud.stamp, cloud.frame_id);
  impl_->Write(topic, cloud.stamp, ToRosMsg(RawCloud(cloud), header));
}

void BagWriter::RecordNextAt(double t) { impl_->next_record_time = t; }

void BagWriter::WriteImu(const std::string& topic, const ImuSample& sample,
                         const std::string& frame_id, double acc_scale) {
  sensor_msgs::Imu msg;
  msg.header = impl_->Header(topic, sample.time, frame_id);
  msg.orientation.w = 1.0;
  msg.orientation_covariance[0] = -1.0;  // ROS convention: orientation not provided
  msg.angular_velocity = ToVector3(sample.gyro);
  msg.linear_acceleration = ToVector3(sample.acc * acc_scale);
  impl_->Write(topic, sample.time, msg);
}

void BagWriter::WriteTransforms(const std::string& topic,
                                const std::vector<FrameTransform>& transforms, double t,
                                bool latched) {
  // The CDR conversion (io/cdr.h) has no TFMessage: a rosbag2 gets no transforms, and a reader
  // of it falls back as for a ROS1 bag without them.
  if (impl_->ros2) return;
  tf2_msgs::TFMessage msg;
  for (const FrameTransform& f : transforms) {
    geometry_msgs::TransformStamped m;
    m.header = impl_->Header(topic, t, f.parent);
    m.child_frame_id = f.child;
    m.transform.translation = ToVector3(f.T_parent_child.translation());
    m.transform.rotation = ToQuaternion(Eigen::Quaterniond(f.T_parent_child.linear()));
    msg.transforms.push_back(m);
  }
  boost::shared_ptr<ros::M_string> header;
  if (latched) {  // the fields rosbag record copies from a latched publisher's connection
    using namespace ros::message_traits;
    header = boost::make_shared<ros::M_string>();
    (*header)["type"] = DataType<tf2_msgs::TFMessage>::value();
    (*header)["md5sum"] = MD5Sum<tf2_msgs::TFMessage>::value();
    (*header)["message_definition"] = Definition<tf2_msgs::TFMessage>::value();
    (*header)["callerid"] = "/ealio";
    (*header)["latching"] = "1";
  }
  impl_->Write(topic, t, msg, header);
}

void BagWriter::WritePose(const std::string& topic, const StampedPose& pose,
                          const std::string& frame_id) {
  geometry_msgs::PoseStamped msg;
  msg.header = impl_->Header(topic, pose.time, frame_id);
  msg.pose.position = ToPoint(pose.p);
  msg.pose.orientation = ToQuaternion(pose.q);
  impl_->Write(topic, pose.time, msg);
}

void BagWriter::WriteOdometry(const std::string& topic, const NavState& state,
                              const std::string& frame_id, const std::string& child_frame_id) {
  nav_msgs::Odometry msg;
  msg.header = impl_->Header(topic, state.time, frame_id);
  msg.child_frame_id = child_frame_id;
  msg.pose.pose.position = ToPoint(state.p_world_imu);
  msg.pose.pose.orientation = ToQuaternion(state.q_world_imu);
  msg.twist.twist.linear = ToVector3(state.v_world);
  impl_->Write(topic, state.time, msg);
}

}  // namespace ealio::io
