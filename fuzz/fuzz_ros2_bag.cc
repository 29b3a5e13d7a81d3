// Any bytes as a rosbag2 storage file (told apart by its first bytes: SQLite or MCAP), read
// the way ealio_run reads one with config/sim_avia.yaml's topics and units, every message
// until the end. The reader promises to end or to throw io::IoError; a crash, another
// exception, a sanitizer report or a leak is a bug.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_util.h"
#include "io/bag_reader.h"
#include "io/io_error.h"

namespace {

// config/sim_avia.yaml's input section, written out: reading the config would build the
// config parser's sources into this target.
ealio::io::BagReaderParams Params() {
  ealio::io::BagReaderParams p;
  p.lidar_topic = "/livox/lidar";
  p.lidar_format = ealio::io::LidarFormat::kLivoxCustom;
  p.imu_topic = "/livox/imu";
  p.imu_acc_scale = ealio::io::kStandardGravity;
  p.gt_topic = "/gt_poses";
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ealio::io::BagReaderParams params = Params();
  const std::string& path = ealio::fuzz::WriteInputFile(data, size, ".ros2");
  try {
    ealio::io::BagReader reader(path, params);
    ealio::io::BagMessage msg;
    while (reader.Next(&msg)) {
      if (msg.kind == ealio::io::BagMessageKind::kLidar) ealio::fuzz::CheckScan(msg.scan);
    }
  } catch (const ealio::io::IoError&) {
    // The expected outcome for damaged input.
  }
  return 0;
}
