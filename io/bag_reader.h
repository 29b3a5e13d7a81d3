// Streams the IMU, LiDAR and ground-truth messages of a ROS1 bag as ealio types, in time
// order, one message at a time (the bag is never loaded whole). No ROS header is needed to
// use it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"
#include "io/measurement_reader.h"
#include "io/message_decode.h"
#include "io/point_cloud.h"

namespace ealio::io {

enum class LidarFormat { kLivoxCustom, kPointCloud2 };

constexpr double kStandardGravity = 9.80665;  // m/s^2 per g

struct BagReaderParams {
  std::string lidar_topic = "/livox/lidar";  // empty: no LiDAR
  LidarFormat lidar_format = LidarFormat::kLivoxCustom;
  CloudDecodeParams cloud;               // PointCloud2 only: the per-point time field
  std::string imu_topic = "/livox/imu";  // empty: no IMU
  double imu_acc_scale = 1.0;            // kStandardGravity for an IMU reporting g (BMI088)
  std::string gt_topic;                  // geometry_msgs/PoseStamped; empty: none
  double start = 0.0;                    // seconds after the bag's first message
  double duration = 0.0;                 // <= 0: to the end
  // s, added to every LiDAR time (the scan's and its points') to put it on the IMU's clock:
  // FAST-LIO's time_offset_lidar_to_imu. The window (start, duration) and the stamp checks
  // read the bag's own times.
  double lidar_time_offset = 0.0;
};

class BagReader final : public MeasurementReader {
 public:
  // Opens the bag and checks every configured topic. Throws IoError: kFileMissing,
  // kNotABag, kBadVersion, kCorrupt, kTopicMissing (listing the topics the bag has),
  // kWrongType. A bag without usable index is read sequentially: its topics are checked as
  // they appear, and a configured topic never seen throws kTopicMissing at the end.
  BagReader(const std::string& path, const BagReaderParams& params);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  // The next message, or false at the end. One bad message costs that message, with a
  // warning naming its topic and record time: a message that does not decode, a damaged
  // chunk of an indexed bag (its messages), a stamp off its topic's clock (io/stamp_check.h),
  // and points timed far from the rest of their scan are skipped and reading goes on.
  // Truncation, damage the sequential reader meets, and 20 undecodable messages of a topic
  // in a row throw IoError (kTruncated, kCorrupt, kBadMessage) after every complete
  // message before it has been returned.
  bool Next(BagMessage* msg) override;

  const BagStats& stats() const override;
  // Non-fatal findings, oldest first (a cloud without per-point time, a bag without index,
  // each skipped message); a caller prints each once and counts them.
  const std::vector<std::string>& warnings() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The message type a LiDAR topic of `format` carries.
MessageType LidarMessageType(LidarFormat format);

// One serialized ROS1 message of `type` as the reader decodes it, for any source of such
// bytes (a bag, a live subscription): the acceleration times params.imu_acc_scale, a scan's
// points by params.cloud and shifted by params.lidar_time_offset, non-finite points dropped
// and counted in *stats (with a PointCloud2 without per-point time). Sets msg's kind and
// payload, not its topic and stamp. Throws IoError (kCorrupt, kBadMessage) naming `what`.
void DecodeMessage(MessageType type, const BagReaderParams& params, const std::string& what,
                   std::vector<std::uint8_t>* bytes, BagMessage* msg, BagStats* stats);

// Every IMU sample of `topic` in `path`, in time order, the accelerometer times acc_scale;
// and every geometry_msgs/PoseStamped of `topic`. For tools that want one stream whole (the
// evaluation's reference, the dead-reckoning bound). Throw as BagReader does; what the reader
// warned of (dropped stamps, skipped chunks) is appended to `warnings` when one is given.
std::vector<ImuSample> ReadImuStream(const std::string& path, const std::string& topic,
                                     double acc_scale,
                                     std::vector<std::string>* warnings = nullptr);
std::vector<StampedPose> ReadPoseStream(const std::string& path, const std::string& topic,
                                        std::vector<std::string>* warnings = nullptr);

}  // namespace ealio::io
