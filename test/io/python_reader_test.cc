// A bag BagWriter wrote, read by ROS's own Python rosbag (Debian's python3-rosbag).
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "io/bag_reader.h"
#include "io/bag_writer.h"
#include "io_test_util.h"
#include "test/common/run_command.h"

namespace ealio::io {
namespace {

TEST(PythonRosbag, ReadsWhatBagWriterWrote) {
  if (ealio::testing::RunCommand("/usr/bin/python3 -c 'import rosbag'").exit_code != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import rosbag (python3-rosbag)";
  for (BagCompression c : {BagCompression::kNone, BagCompression::kBz2, BagCompression::kLz4}) {
    const std::string path = testing::TempPath("py.bag");
    const double t0 = 1600000000.0;
    {
      BagWriter w(path, c);
      for (int i = 0; i < 7; ++i) {
        w.WriteImu("/livox/imu", testing::MakeImu(t0 + 0.01 * i, i), "imu", 1.0 / 9.80665);
      }
      w.WriteLivox("/livox/lidar", testing::MakeScan(t0, 20), "livox");
      w.WritePointCloud2("/velodyne_points", testing::MakeScan(t0, 30), "velodyne");
      StampedPose pose;
      pose.time = t0;
      pose.p.y() = 2.5;
      w.WritePose("/gt_poses", pose, "world");
    }
    const auto [status, out] = ealio::testing::RunCommand(
        "/usr/bin/python3 " EALIO_SOURCE_DIR "/test/io/read_bag.py '" + path + "'");
    ASSERT_EQ(status, 0) << out;
    EXPECT_NE(out.find("topic /livox/imu sensor_msgs/Imu 7\n"), std::string::npos) << out;
    EXPECT_NE(out.find("topic /livox/lidar livox_ros_driver/CustomMsg 1\n"), std::string::npos);
    EXPECT_NE(out.find("topic /velodyne_points sensor_msgs/PointCloud2 1\n"), std::string::npos);
    EXPECT_NE(out.find("topic /gt_poses geometry_msgs/PoseStamped 1\n"), std::string::npos);
    // Point 1 of MakeScan: x = 0.5, line 1, offset 5 ms up to the double rounding of its
    // absolute time; timebase = t0 in ns.
    const long offset = std::lround(((t0 + 0.1 / 20) - t0) * 1e9);
    EXPECT_NE(out.find("livox 20 1600000000000000000 0.500000 " + std::to_string(offset) + " 1\n"),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("imu 1600000000.000000000 1.000000\n"), std::string::npos) << out;
    EXPECT_NE(out.find("cloud 30 22 x,y,z,intensity,ring,time\n"), std::string::npos) << out;
    EXPECT_NE(out.find("pose 2.500000 1.000000\n"), std::string::npos) << out;
  }
}

}  // namespace
}  // namespace ealio::io
