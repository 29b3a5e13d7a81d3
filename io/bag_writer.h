// Writes ROS1 bags (format 2.0) of the message types ealio reads, with correct md5sums and
// message definitions so that other ROS tools read them. No ROS runtime: Debian's
// rosbag_storage does the file format. The same messages can go to a rosbag2 instead: a
// folder with metadata.yaml and an SQLite .db3, or one .mcap file, the messages in CDR
// under their ROS2 types (livox_ros_driver2/msg/CustomMsg for the Livox scans).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"
#include "io/livox_message.h"
#include "io/point_cloud.h"
#include "io/tf_message.h"

namespace ealio::io {

enum class BagFormat { kRos1, kRos2Sqlite, kRos2Mcap };

// ROS1 bags: none, bz2, lz4 chunks. MCAP: none, lz4 (frames), zstd. SQLite: none.
enum class BagCompression { kNone, kBz2, kLz4, kZstd };

// "ros1", "ros2-sqlite", "ros2-mcap" to a format; false for another name.
bool ParseBagFormat(const std::string& name, BagFormat* format);
// What each format is written with unless asked otherwise: lz4 (ROS1), none (SQLite), zstd
// (MCAP).
BagCompression DefaultCompression(BagFormat format);

// Bag record times: a scan is recorded at scan.time_end (when a driver would publish it, so
// a reader in record order has the IMU samples up to the scan's end before the scan), every
// other message at its header stamp. ROS times must be > 0: a time <= 0 throws
// IoError(kWriteFailed). Every write failure throws IoError(kWriteFailed) naming the bag.

class BagWriter {
 public:
  // Creates (truncates) the bag at `path`. Throws IoError(kWriteFailed) if it cannot.
  // `chunk_bytes` > 0 closes a chunk at that size instead of rosbag's 768 kB: a writer that
  // may be killed loses at most its open chunk, and a reader of the unindexed bag gets every
  // chunk before it.
  explicit BagWriter(const std::string& path, BagCompression compression = BagCompression::kLz4,
                     std::uint32_t chunk_bytes = 0);
  // A bag of `format`: for kRos2Sqlite `path` is the bag folder (created), for kRos2Mcap the
  // .mcap file. A compression the format has not throws IoError(kWriteFailed); chunk_bytes
  // is the MCAP chunk size there (0: 768 kB).
  BagWriter(const std::string& path, BagFormat format, BagCompression compression,
            std::uint32_t chunk_bytes = 0);
  ~BagWriter();  // closes the bag
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // livox_ros_driver/CustomMsg: header.stamp = timebase = scan.time_begin, per-point
  // offset_time = (point.time - time_begin) in ns; x y z, reflectivity = intensity, tag, line.
  void WriteLivox(const std::string& topic, const LidarScan& scan, const std::string& frame_id);

  // sensor_msgs/PointCloud2 in the Velodyne layout: x y z intensity (float32), ring (uint16),
  // time (float32, seconds relative to header.stamp = scan.time_begin).
  void WritePointCloud2(const std::string& topic, const LidarScan& scan,
                        const std::string& frame_id);

  // sensor_msgs/Imu; linear_acceleration = sample.acc * acc_scale (1/9.80665 writes in g).
  void WriteImu(const std::string& topic, const ImuSample& sample, const std::string& frame_id,
                double acc_scale = 1.0);

  // geometry_msgs/PoseStamped (BotanicGarden's /gt_poses).
  void WritePose(const std::string& topic, const StampedPose& pose, const std::string& frame_id);

  // nav_msgs/Odometry of an estimate (pose and twist in the world frame).
  void WriteOdometry(const std::string& topic, const NavState& state, const std::string& frame_id,
                     const std::string& child_frame_id);

  // tf2_msgs/TFMessage of `transforms`, recorded and stamped at `t`. `latched` marks the
  // connection as rosbag record marks a latched publisher's (/tf_static): "latching=1" and a
  // callerid in its connection header. A rosbag2 writer writes none (no CDR for TFMessage).
  void WriteTransforms(const std::string& topic, const std::vector<FrameTransform>& transforms,
                       double t, bool latched);

  // Any PointCloud2 layout (other drivers' conventions, padded points), recorded at its stamp.
  void WriteCloud(const std::string& topic, const RawCloud& cloud);

  // Any CustomMsg, as given (point_num is not checked), recorded at its stamp.
  void WriteLivoxCloud(const std::string& topic, const LivoxCloud& cloud);

  // Records the next message written at time `t` instead of its own: a stamp that
  // disagrees with its arrival, as a faulty driver writes it (tests of the reader).
  void RecordNextAt(double t);

  // Writes the index and closes the file; further writes throw. Idempotent.
  void Close();

  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ealio::io
