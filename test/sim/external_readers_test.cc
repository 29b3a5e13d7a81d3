// A generated sequence is a real ROS bag: ealio_bag_info and ROS's own Python reader (Debian's
// python3-rosbag) both read it.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sim/sequence.h"

namespace ealio::sim {
namespace {

namespace fs = std::filesystem;

std::string RunCommand(const std::string& cmd, int* code) {
  std::string out;
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return out;
  char buf[4096];
  while (fgets(buf, sizeof(buf), pipe)) out += buf;
  const int status = pclose(pipe);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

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
  int code = -1;
  const std::string out = RunCommand(
      std::string(EALIO_BINARY_DIR) + "/apps/ealio_bag_info --bag " + GeneratedBag().bag, &code);
  ASSERT_EQ(code, 0) << out;
  for (const char* topic :
       {"/livox/lidar", "/livox/imu", "/imu/data", "/velodyne_points", "/gt_poses"}) {
    EXPECT_NE(out.find(topic), std::string::npos) << topic << "\n" << out;
  }
  EXPECT_NE(out.find("livox_ros_driver/CustomMsg"), std::string::npos) << out;
}

TEST(GeneratedBag, PassesTheRosPythonReader) {
  int code = -1;
  RunCommand("/usr/bin/python3 -c 'import rosbag'", &code);
  if (code != 0) GTEST_SKIP() << "Debian's python3-rosbag is not installed";
  const std::string out = RunCommand(
      "/usr/bin/python3 " EALIO_SOURCE_DIR "/test/io/read_bag.py " + GeneratedBag().bag, &code);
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
