// What a bag says about its sensors, read from its first seconds: the LiDAR and IMU topics
// with their rates and frame ids, each LiDAR's layout (per-point time field, field of view),
// each IMU's accelerometer magnitude at the start, and the transforms of /tf_static (all of
// them) and /tf. The facts a configuration is inferred from (lio/config_inference.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/tf_message.h"

namespace ealio::io {

struct ProbedTopic {
  std::string topic;
  std::string type;
  std::uint64_t count = 0;  // messages in the probed window
  double rate = 0.0;        // Hz over the window; 0 with fewer than two messages
  std::string frame_id;     // header.frame_id of the first message (LiDAR and IMU topics)
  // LiDAR topics (CustomMsg v1 or v2, PointCloud2), from the first message that decodes.
  bool lidar = false;
  bool livox_custom = false;  // a CustomMsg (else PointCloud2)
  std::string point_time;     // PointCloud2: the input.point_time `auto` resolves to, or "none"
  bool livox_fields = false;  // PointCloud2 with Livox's tag and line fields
  double share_behind = 0.0;  // of the points with x < 0: a field of view past 180 degrees
  // IMU topics: the median |linear_acceleration| over the first kStillSeconds, as recorded.
  bool imu = false;
  double acc_norm = 0.0;
  std::uint64_t acc_samples = 0;
};

struct BagProbe {
  std::string path;
  double seconds = 0.0;                   // the window probed, from the bag's first message
  std::vector<ProbedTopic> topics;        // every topic of the bag, sorted by name
  std::vector<FrameTransform> tf_static;  // every message's, in record order
  std::vector<FrameTransform> tf;         // the window's, in record order
  std::string damage;  // where a cut or damaged bag stopped the probe; "" for none
};

constexpr double kProbeSeconds = 10.0;
constexpr double kStillSeconds = 1.0;  // the still start the accelerometer unit is read from

// Reads the first `seconds` of the bag (and /tf_static whole). A message that does not
// decode is passed over, and a cut or damaged bag is probed up to the damage (the run's
// reader reports both). Throws IoError as OpenBagSource does.
BagProbe ProbeBag(const std::string& path, double seconds = kProbeSeconds);

// The LiDAR and IMU message types ealio reads, as bags name them.
bool IsLidarType(const std::string& type);
bool IsImuType(const std::string& type);

}  // namespace ealio::io
