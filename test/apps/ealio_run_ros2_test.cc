// ealio_run and ealio_eval on the same simulated sequence written as a ROS1 bag, a rosbag2
// SQLite folder and an MCAP file: the format never shows in the result.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "../lio/sim_fixture.h"
#include "io/bag_writer.h"
#include "test/common/run_command.h"

namespace ealio {
namespace io {

void PrintTo(BagFormat format, std::ostream* os) {
  *os << (format == BagFormat::kRos2Mcap     ? "ros2-mcap"
          : format == BagFormat::kRos2Sqlite ? "ros2-sqlite"
                                             : "ros1");
}

}  // namespace io
namespace {

// The demo scene, 3 s (2 s still, 1 s moving), in `format`.
const lio::testing::SimSequence& Sequence(io::BagFormat format, const std::string& name) {
  sim::SequenceSpec spec;
  spec.name = "ros2_formats";
  spec.scene = "demo";
  spec.duration = 3.0;
  spec.seed = 11;
  static std::map<std::string, lio::testing::SimSequence> cache;
  if (!cache.count(name))
    cache[name] = lio::testing::CachedSequence(spec, "formats_" + name, format);
  return cache.at(name);
}

std::string RunTrajectory(const std::string& bag, const std::string& name) {
  const std::string out = std::string(EALIO_BINARY_DIR) + "/test_data/formats_run_" + name;
  std::filesystem::remove_all(out);
  const testing::CommandResult r = testing::RunCommand(
      std::string(EALIO_BINARY_DIR) + "/apps/ealio_run --bag " + bag + " --config " +
      EALIO_SOURCE_DIR + "/config/sim_avia.yaml --out " + out + " --progress=false");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out + "/trajectory.tum");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class EalioRunFormats : public ::testing::TestWithParam<io::BagFormat> {};

TEST_P(EalioRunFormats, GiveTheTrajectoryOfTheRos1Bag) {
  const std::string name = GetParam() == io::BagFormat::kRos2Mcap ? "mcap" : "sqlite";
  const std::string ros1 =
      RunTrajectory(Sequence(io::BagFormat::kRos1, "ros1").output.bag, "ros1_" + name);
  const auto& seq = Sequence(GetParam(), name);
  const std::string ros2 = RunTrajectory(seq.output.bag, name);
  EXPECT_GT(ros1.size(), 500u);
  EXPECT_EQ(ros2, ros1);  // byte for byte

  const testing::CommandResult eval = testing::RunCommand(
      std::string(EALIO_BINARY_DIR) + "/apps/ealio_eval --est " + EALIO_BINARY_DIR +
      "/test_data/formats_run_" + name + "/trajectory.tum --ref_bag " + seq.output.bag +
      " --ref_topic /gt_poses --align origin");
  EXPECT_EQ(eval.exit_code, 0) << eval.output;
}

INSTANTIATE_TEST_SUITE_P(Ros2, EalioRunFormats,
                         ::testing::Values(io::BagFormat::kRos2Sqlite, io::BagFormat::kRos2Mcap),
                         [](const auto& info) {
                           return std::string(info.param == io::BagFormat::kRos2Mcap ? "Mcap"
                                                                                     : "Sqlite");
                         });

}  // namespace
}  // namespace ealio
