// Any bytes as a serialized tf2_msgs/TFMessage, decoded and chained between its first
// transform's frames; and as a message whose header's frame_id is read. Only io::IoError may
// come out, and a chain that does come out is a rigid transform.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz/fuzz_util.h"
#include "io/io_error.h"
#include "io/tf_message.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  try {
    ealio::io::DecodeHeaderFrameId(bytes, "fuzz");
  } catch (const ealio::io::IoError&) {
  }
  try {
    const std::vector<ealio::io::FrameTransform> tf = ealio::io::DecodeTfMessage(bytes, "fuzz");
    if (tf.empty()) return 0;
    const auto T = ealio::io::ChainTransforms(tf, tf.back().child, tf.front().parent);
    if (T) {
      EALIO_FUZZ_CHECK(T->matrix().allFinite());
      EALIO_FUZZ_CHECK(std::abs(T->linear().determinant() - 1.0) < 1e-6);
    }
  } catch (const ealio::io::IoError&) {
  }
  return 0;
}
