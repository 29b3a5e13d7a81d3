// Any bytes as the text of a configuration file (lio::ParseConfig, what LoadConfig runs on a
// file's content). The loader promises a Config or a lio::ConfigError naming the key; a YAML
// exception escaping, a crash, a sanitizer report or a config that loads with a broken
// extrinsic (NaN, not a rotation) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_util.h"
#include "lio/config.h"

namespace {

void CheckTransform(const Eigen::Isometry3d& T) {
  EALIO_FUZZ_CHECK(T.matrix().allFinite());
  EALIO_FUZZ_CHECK(T.linear().isUnitary(1e-6) && T.linear().determinant() > 0.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ealio::lio::Config config = ealio::lio::ParseConfig(text, "fuzz.yaml");
    CheckTransform(config.odometry.T_imu_lidar);
    CheckTransform(config.T_imu_gt);
  } catch (const ealio::lio::ConfigError&) {
  }
  return 0;
}
