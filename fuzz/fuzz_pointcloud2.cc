// Any bytes as a serialized sensor_msgs/PointCloud2, decoded and converted to a scan under
// every per-point time convention (each reads other fields, types and scales). Only
// io::IoError may come out, and every scan that does come out keeps LidarScan's promises.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz/fuzz_util.h"
#include "io/io_error.h"
#include "io/message_decode.h"
#include "io/point_cloud.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using ealio::io::TimeConvention;
  std::vector<std::uint8_t> bytes(data, data + size);
  ealio::io::RawCloud cloud;
  try {
    cloud = ealio::io::DecodePointCloud2(bytes, "fuzz");
  } catch (const ealio::io::IoError&) {
    return 0;
  }
  for (TimeConvention time :
       {TimeConvention::kAuto, TimeConvention::kVelodyne, TimeConvention::kOuster,
        TimeConvention::kHesai, TimeConvention::kLivox, TimeConvention::kCustom,
        TimeConvention::kNone}) {
    ealio::io::CloudDecodeParams params;
    params.time = time;
    if (time == TimeConvention::kCustom) {
      // A configured field of whatever type the message gives it, absolute or relative.
      params.time_field = cloud.fields.empty() ? "time" : cloud.fields.back().name;
      params.time_scale = 1e-6;
      params.time_absolute = cloud.width % 2 == 1;
    }
    try {
      ealio::io::CloudDecodeStats stats;
      const ealio::LidarScan scan = ealio::io::DecodeCloud(cloud, params, "fuzz", &stats);
      ealio::fuzz::CheckScan(scan);
      EALIO_FUZZ_CHECK(scan.points.size() + stats.points_dropped_nonfinite ==
                       static_cast<std::uint64_t>(cloud.width) * cloud.height);
    } catch (const ealio::io::IoError&) {
    }
  }
  return 0;
}
