// Any bytes as a bag file, read the way ealio_run reads one (the topics, types and units of
// config/sim_avia.yaml), every message until the end. The reader promises to end or to throw
// io::IoError; a crash, another exception, a sanitizer report or a leak is a bug.
#include <cstddef>
#include <cstdint>

#include <console_bridge/console.h>

#include "fuzz/fuzz_util.h"
#include "io/bag_reader.h"
#include "io/io_error.h"
#include "lio/config.h"

namespace {

const ealio::io::BagReaderParams& Params() {
  static const ealio::io::BagReaderParams params =
      ealio::lio::LoadConfig(EALIO_SOURCE_DIR "/config/sim_avia.yaml").input;
  return params;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // rosbag logs every damaged record it meets; the fuzzer would spend its time printing.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  Params();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = ealio::fuzz::WriteInputFile(data, size, ".bag");
  try {
    ealio::io::BagReader reader(path, Params());
    ealio::io::BagMessage msg;
    while (reader.Next(&msg)) {
      if (msg.kind == ealio::io::BagMessageKind::kLidar) ealio::fuzz::CheckScan(msg.scan);
    }
  } catch (const ealio::io::IoError&) {
    // The expected outcome for damaged input.
  }
  return 0;
}
