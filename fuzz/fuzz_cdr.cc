// Any bytes as a CDR message: the first byte picks the type (io::MessageType's order: Imu,
// PointCloud2, Livox CustomMsg, PoseStamped, Odometry), the rest is converted to the ROS1
// serialization and decoded as the bag reader decodes it. Either step may throw io::IoError;
// what converts must convert back to the same CDR, and a decoded scan must be sound.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz/fuzz_util.h"
#include "io/cdr.h"
#include "io/io_error.h"
#include "io/livox_message.h"
#include "io/message_decode.h"

namespace io = ealio::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || data[0] > static_cast<std::uint8_t>(io::MessageType::kOdometry)) return 0;
  const auto type = static_cast<io::MessageType>(data[0]);
  try {
    std::vector<std::uint8_t> ros1 = io::CdrToRos1(type, data + 1, size - 1);
    const std::vector<std::uint8_t> back = io::Ros1ToCdr(type, ros1.data(), ros1.size());
    // The input may pad with other bytes than zero or end with extra bytes; the
    // conversion of the conversion is exact.
    std::vector<std::uint8_t> ros1_again = io::CdrToRos1(type, back.data(), back.size());
    EALIO_FUZZ_CHECK(ros1_again == ros1);
    std::uint64_t dropped = 0;
    switch (type) {
      case io::MessageType::kImu:
        io::DecodeImu(ros1, 1.0, "cdr");
        break;
      case io::MessageType::kPointCloud2:
        io::DecodePointCloud2(ros1, "cdr");
        break;
      case io::MessageType::kLivoxCustom:
        ealio::fuzz::CheckScan(io::DecodeLivoxCloud(io::DecodeLivox(ros1, "cdr"), "cdr", &dropped));
        break;
      case io::MessageType::kPoseStamped:
        io::DecodePose(ros1, "cdr");
        break;
      case io::MessageType::kOdometry:
        break;
    }
  } catch (const io::IoError&) {
    // The expected outcome for most inputs.
  }
  return 0;
}
