// livox_ros_driver/CustomMsg without ROS: the message's fields as a plain struct, so that
// tools and tests can write any CustomMsg (including inconsistent ones) and read it back.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"

namespace ealio::io {

struct LivoxPoint {
  std::uint32_t offset_time = 0;  // ns after timebase
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
  std::uint8_t reflectivity = 0;
  std::uint8_t tag = 0;
  std::uint8_t line = 0;
};

struct LivoxCloud {
  double stamp = 0.0;  // header.stamp, seconds
  std::string frame_id;
  std::uint64_t timebase = 0;  // ns, the time of the first point
  std::uint32_t point_num = 0;
  std::uint8_t lidar_id = 0;
  std::vector<LivoxPoint> points;
};

// The CustomMsg BagWriter::WriteLivox writes for `scan` (see there). Throws
// IoError(kBadMessage) if a point lies before time_begin or more than 4.29 s after it.
LivoxCloud EncodeLivoxCloud(const LidarScan& scan, const std::string& frame_id);

// Converts a CustomMsg to a scan: point time = (timebase + offset_time) * 1e-9, reflectivity
// as intensity. Points with non-finite coordinates are dropped and counted in *dropped.
// Throws IoError(kBadMessage) naming `what` if point_num disagrees with the points array or
// timebase + offset_time would overflow 64 bits.
LidarScan DecodeLivoxCloud(const LivoxCloud& cloud, const std::string& what,
                           std::uint64_t* dropped);

}  // namespace ealio::io
