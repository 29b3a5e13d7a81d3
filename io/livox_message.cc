#include "io/livox_message.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/io_error.h"

namespace ealio::io {

LivoxCloud EncodeLivoxCloud(const LidarScan& scan, const std::string& frame_id) {
  LivoxCloud cloud;
  cloud.stamp = scan.time_begin;
  cloud.frame_id = frame_id;
  cloud.timebase = static_cast<std::uint64_t>(std::llround(scan.time_begin * 1e9));
  cloud.point_num = static_cast<std::uint32_t>(scan.points.size());
  cloud.points.reserve(scan.points.size());
  for (const LidarPoint& p : scan.points) {
    const double offset_ns = std::round((p.time - scan.time_begin) * 1e9);
    if (!(offset_ns >= 0.0 && offset_ns <= std::numeric_limits<std::uint32_t>::max())) {
      throw IoError(IoErrorCode::kBadMessage,
                    "Livox scan at t=" + std::to_string(scan.time_begin) +
                        ": a point time is before time_begin or past the uint32 ns offset range");
    }
    LivoxPoint q;
    q.offset_time = static_cast<std::uint32_t>(offset_ns);
    q.x = p.p_lidar.x();
    q.y = p.p_lidar.y();
    q.z = p.p_lidar.z();
    q.reflectivity = static_cast<std::uint8_t>(std::clamp(std::lround(p.intensity), 0L, 255L));
    q.tag = p.tag;
    q.line = p.line;
    cloud.points.push_back(q);
  }
  return cloud;
}

LidarScan DecodeLivoxCloud(const LivoxCloud& cloud, const std::string& what,
                           std::uint64_t* dropped) {
  if (cloud.point_num != cloud.points.size()) {
    throw IoError(IoErrorCode::kBadMessage,
                  what + ": CustomMsg point_num " + std::to_string(cloud.point_num) +
                      " disagrees with its " + std::to_string(cloud.points.size()) + " points");
  }
  // timebase + offset_time must not wrap around: a timebase this close to 2^64 ns (the year
  // 2554) is a corrupt field, and wrapping would put points before the scan's start.
  if (cloud.timebase >
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint32_t>::max()) {
    throw IoError(
        IoErrorCode::kBadMessage,
        what + ": CustomMsg timebase " + std::to_string(cloud.timebase) + " ns is out of range");
  }
  LidarScan scan;
  scan.time_begin = static_cast<double>(cloud.timebase) * 1e-9;
  scan.time_end = scan.time_begin;
  scan.points.reserve(cloud.points.size());
  std::uint64_t bad = 0;
  for (const LivoxPoint& q : cloud.points) {
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
      ++bad;
      continue;
    }
    LidarPoint p;
    p.p_lidar = Eigen::Vector3f(q.x, q.y, q.z);
    // Sum in integer ns first: timebase + offset_time is exact there.
    p.time = static_cast<double>(cloud.timebase + q.offset_time) * 1e-9;
    p.intensity = q.reflectivity;
    p.tag = q.tag;
    p.line = q.line;
    scan.time_end = std::max(scan.time_end, p.time);
    scan.points.push_back(p);
  }
  if (dropped) *dropped += bad;
  return scan;
}

}  // namespace ealio::io
