// sensor_msgs/PointCloud2 without ROS: the message's layout as a plain struct, the decoder
// that turns any common LiDAR driver's layout into a LidarScan, and the Velodyne encoder.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"

namespace ealio::io {

// sensor_msgs/PointField datatypes (the values are the message's constants).
enum class FieldType : std::uint8_t {
  kInt8 = 1,
  kUint8 = 2,
  kInt16 = 3,
  kUint16 = 4,
  kInt32 = 5,
  kUint32 = 6,
  kFloat32 = 7,
  kFloat64 = 8,
};

// Size in bytes of one value of `type`, 0 for a value outside the enum.
int FieldTypeSize(FieldType type);

struct CloudField {
  std::string name;
  std::uint32_t offset = 0;
  FieldType type = FieldType::kFloat32;
  std::uint32_t count = 1;
};

// The content of a sensor_msgs/PointCloud2 message.
struct RawCloud {
  double stamp = 0.0;  // header.stamp, seconds
  std::string frame_id;
  std::uint32_t height = 1;
  std::uint32_t width = 0;
  std::vector<CloudField> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0;
  std::uint32_t row_step = 0;
  std::vector<std::uint8_t> data;
  bool is_dense = true;
};

// How per-point time is stored. kAuto looks for the fields below, in this order.
enum class TimeConvention {
  kAuto,
  kVelodyne,  // "time", float32 (or float64) seconds relative to header.stamp
  kOuster,    // "t", uint32 nanoseconds relative to header.stamp
  kHesai,     // "timestamp", float64 absolute seconds
  kLivox,     // "offset_time", uint32 nanoseconds relative to header.stamp
  kCustom,    // `time_field` scaled by `time_scale` to seconds, relative unless absolute
  kNone,      // ignore any time field: the scan is instantaneous at header.stamp
};

// The input.point_time name of a convention ("velodyne", "auto", ...), the field a fixed one
// reads ("time", "t", "timestamp", "offset_time"; "" for auto, custom and none), and every
// convention in the order the config lists them.
const char* TimeConventionName(TimeConvention c);
const char* TimeConventionField(TimeConvention c);
const std::vector<TimeConvention>& AllTimeConventions();

struct CloudDecodeParams {
  TimeConvention time = TimeConvention::kAuto;
  // Only for kCustom.
  std::string time_field;
  double time_scale = 1.0;
  bool time_absolute = false;
};

struct CloudDecodeStats {
  std::uint64_t points_dropped_nonfinite = 0;  // NaN/inf coordinates or time (dropped)
  bool has_point_time = false;                 // false: treated as instantaneous at header.stamp
  std::string time_field;                      // the field the times were read from, empty if none
};

// Decodes x, y, z (required), intensity (or reflectivity), ring (or line) and per-point time.
// Points with non-finite coordinates or time are dropped and counted. Throws IoError(kBadMessage)
// naming `what` (e.g. "bag.bag topic /points message 12") for a missing x/y/z, an unknown
// time-field type, fields outside point_step, data shorter than the layout says, or a ring/line
// value outside 0..255.
LidarScan DecodeCloud(const RawCloud& cloud, const CloudDecodeParams& params,
                      const std::string& what, CloudDecodeStats* stats);

// The Velodyne layout BagWriter::WritePointCloud2 writes: x y z intensity (float32), ring
// (uint16), time (float32 seconds relative to stamp = scan.time_begin), packed, 22 bytes.
RawCloud EncodeVelodyneCloud(const LidarScan& scan, const std::string& frame_id);

}  // namespace ealio::io
