// Any bytes as a serialized livox_ros_driver/CustomMsg, decoded and converted to a scan. Only
// io::IoError may come out, and a scan that does come out keeps LidarScan's promises.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz/fuzz_util.h"
#include "io/io_error.h"
#include "io/livox_message.h"
#include "io/message_decode.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  try {
    const ealio::io::LivoxCloud cloud = ealio::io::DecodeLivox(bytes, "fuzz");
    std::uint64_t dropped = 0;
    const ealio::LidarScan scan = ealio::io::DecodeLivoxCloud(cloud, "fuzz", &dropped);
    ealio::fuzz::CheckScan(scan);
    EALIO_FUZZ_CHECK(scan.points.size() + dropped == cloud.points.size());
  } catch (const ealio::io::IoError&) {
  }
  return 0;
}
