// A generated sequence is a real ROS bag: ealio_bag_info and ROS's own Python reader (Debian's
// python3-rosbag) both read it.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sim/sequence.h"
#include "test/common/run_command.h"

namespace ealio::sim {
namespace {

namespace fs = std::filesystem;

const SequenceOutput& GeneratedBag() {
  static const SequenceOutput out = [] {
    // One folder per process: ctest runs the tests of this file in parallel processes.
    const fs::path dir =
        fs::path(EALIO_BINARY_DIR) / "test_sim_out" / ("external" + std::to_string(::getpid()));
    fs::remove_all(dir);
    SequenceSpec spec;
    spec.name = "external";
    spec.scene = "demo";
    spec.sensor = "avia+vlp16";
    spec.duration = 2.5;
    spec.seed = 5;
    return GenerateSequence(spec, dir.string(), std::string(EALIO_SOURCE_DIR) + "/config");
  }();
  return out;
}

TEST(GeneratedBag, PassesEalioBagInfo) {
  const auto [code, out] = testing::RunCommand(std::string(EALIO_BINARY_DIR) +
                                               "/apps/ealio_bag_info --bag " + GeneratedBag().bag);
  ASSERT_EQ(code, 0) << out;
  for (const char* topic :
       {"/livox/lidar", "/livox/imu", "/imu/data", "/velodyne_points", "/gt_poses"}) {
    EXPECT_NE(out.find(topic), std::string::npos) << topic << "\n" << out;
  }
  EXPECT_NE(out.find("livox_ros_driver/CustomMsg"), std::string::npos) << out;
  // The VLP-16's PointCloud2: its fields, and the convention `auto` picks for them.
  EXPECT_NE(out.find("fields: x:float32 y:float32 z:float32"), std::string::npos) << out;
  EXPECT_NE(out.find("time:float32"), std::string::npos) << out;
  EXPECT_NE(out.find("input.point_time auto reads: velodyne (time)"), std::string::npos) << out;
}

TEST(GeneratedBag, PassesTheRosPythonReader) {
  if (testing::RunCommand("/usr/bin/python3 -c 'import rosbag'").exit_code != 0) {
    GTEST_SKIP() << "Debian's python3-rosbag is not installed";
  }
  const auto [code, out] = testing::RunCommand(
      "/usr/bin/python3 " EALIO_SOURCE_DIR "/test/io/read_bag.py " + GeneratedBag().bag);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("topic /livox/lidar livox_ros_driver/CustomMsg 25\n"), std::string::npos)
      << out;
  EXPECT_NE(out.find("topic /velodyne_points sensor_msgs/PointCloud2 25\n"), std::string::npos)
      << out;
  EXPECT_NE(out.find("topic /livox/imu sensor_msgs/Imu"), std::string::npos) << out;
  EXPECT_NE(out.find("topic /imu/data sensor_msgs/Imu"), std::string::npos) << out;
  EXPECT_NE(out.find("topic /gt_poses geometry_msgs/PoseStamped"), std::string::npos) << out;
}

}  // namespace
}  // namespace ealio::sim
