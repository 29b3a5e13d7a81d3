// What every input format yields, whatever it is (a ROS bag, a folder of point clouds): IMU
// samples, LiDAR scans and reference poses as ealio types, one at a time, in time order. The
// pipeline reads a MeasurementReader and never learns which format fed it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"

namespace ealio::io {

enum class BagMessageKind { kImu, kLidar, kPose };

struct BagMessage {
  BagMessageKind kind = BagMessageKind::kImu;
  std::string topic;
  double stamp = 0.0;  // bag record time, seconds
  ImuSample imu;       // kImu
  LidarScan scan;      // kLidar
  StampedPose pose;    // kPose
};

struct BagStats {
  std::uint64_t imu = 0;
  std::uint64_t scans = 0;
  std::uint64_t poses = 0;
  std::uint64_t points = 0;                    // kept
  std::uint64_t points_dropped_nonfinite = 0;  // NaN/inf coordinates
  std::uint64_t scans_without_point_time = 0;  // taken as instantaneous at header.stamp
  std::uint64_t points_dropped_time = 0;       // timed far from the rest of their scan
  std::uint64_t stamps_dropped = 0;            // messages off their topic's clock
  std::uint64_t messages_skipped = 0;          // messages that did not decode
  std::uint64_t damage_skipped = 0;            // damaged chunks and records skipped
  bool indexed = true;  // false: read sequentially (no usable index), in file order
};

class MeasurementReader {
 public:
  virtual ~MeasurementReader() = default;
  // The next message, or false at the end. Throws IoError for input it cannot go on past, after
  // every complete message before it has been returned.
  virtual bool Next(BagMessage* msg) = 0;
  virtual const BagStats& stats() const = 0;
  // Non-fatal findings, oldest first; a caller prints each once and counts them.
  virtual const std::vector<std::string>& warnings() const = 0;
};

}  // namespace ealio::io
