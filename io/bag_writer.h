// Writes ROS1 bags (format 2.0) of the message types ealio reads, with correct md5sums and
// message definitions so that other ROS tools read them. No ROS runtime: Debian's
// rosbag_storage does the file format.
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

enum class BagCompression { kNone, kBz2, kLz4 };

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
  // callerid in its connection header.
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
