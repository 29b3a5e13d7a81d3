#include <gtest/gtest.h>

#include "io/bag_reader.h"
#include "io/bag_writer.h"
#include "io/io_error.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

using testing::MakeImu;
using testing::MakeScan;
using testing::TempPath;

constexpr double kT0 = 1600000000.0;

// A bag with every supported type: 3 Livox scans, 3 PointCloud2 scans, 60 IMU samples
// (written in g), 3 poses, 3 odometry messages.
void WriteAll(const std::string& path, BagCompression compression) {
  BagWriter w(path, compression);
  for (int i = 0; i < 60; ++i) {
    w.WriteImu("/livox/imu", MakeImu(kT0 + 0.005 * i, i), "imu", 1.0 / kStandardGravity);
  }
  for (int k = 0; k < 3; ++k) {
    w.WriteLivox("/livox/lidar", MakeScan(kT0 + 0.1 * k, 50 + k), "livox");
    w.WritePointCloud2("/velodyne_points", MakeScan(kT0 + 0.1 * k, 40 + k), "velodyne");
    StampedPose p;
    p.time = kT0 + 0.1 * k;
    p.p = Eigen::Vector3d(k, 2.0 * k, -1.0);
    p.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ()));
    w.WritePose("/gt_poses", p, "world");
    NavState s;
    s.time = p.time;
    w.WriteOdometry("/odom", s, "world", "imu");
  }
  w.Close();
}

void ExpectScanEq(const LidarScan& want, const LidarScan& got, bool has_tag) {
  ASSERT_EQ(want.points.size(), got.points.size());
  EXPECT_NEAR(want.time_begin, got.time_begin, 1e-6);
  EXPECT_NEAR(want.time_end, got.time_end, 1e-6);
  for (size_t i = 0; i < want.points.size(); ++i) {
    EXPECT_EQ(want.points[i].p_lidar, got.points[i].p_lidar);
    EXPECT_NEAR(want.points[i].time, got.points[i].time, 1e-6);
    EXPECT_EQ(want.points[i].intensity, got.points[i].intensity);
    EXPECT_EQ(want.points[i].line, got.points[i].line);
    if (has_tag) {
      EXPECT_EQ(want.points[i].tag, got.points[i].tag);
    }
  }
}

class BagRoundTrip : public ::testing::TestWithParam<BagCompression> {};

TEST_P(BagRoundTrip, LivoxImuAndPosesComeBackEqualInTimeOrder) {
  const std::string path = TempPath("all.bag");
  WriteAll(path, GetParam());
  BagReaderParams params;
  params.imu_acc_scale = kStandardGravity;
  params.gt_topic = "/gt_poses";
  BagReader reader(path, params);
  BagMessage msg;
  int imu = 0, scans = 0, poses = 0;
  double last = 0.0;
  while (reader.Next(&msg)) {
    EXPECT_GE(msg.stamp, last);
    last = msg.stamp;
    if (msg.kind == BagMessageKind::kImu) {
      const ImuSample want = MakeImu(kT0 + 0.005 * imu, imu);
      EXPECT_NEAR(msg.imu.time, want.time, 1e-6);
      EXPECT_LT((msg.imu.acc - want.acc).norm(), 1e-9);
      EXPECT_EQ(msg.imu.gyro, want.gyro);
      ++imu;
    } else if (msg.kind == BagMessageKind::kLidar) {
      EXPECT_EQ(msg.topic, "/livox/lidar");
      ExpectScanEq(MakeScan(kT0 + 0.1 * scans, 50 + scans), msg.scan, true);
      ++scans;
    } else {
      EXPECT_NEAR(msg.pose.time, kT0 + 0.1 * poses, 1e-6);
      EXPECT_EQ(msg.pose.p, Eigen::Vector3d(poses, 2.0 * poses, -1.0));
      EXPECT_NEAR(msg.pose.q.z(), std::sin(0.05 * poses), 1e-12);
      ++poses;
    }
  }
  EXPECT_EQ(imu, 60);
  EXPECT_EQ(scans, 3);
  EXPECT_EQ(poses, 3);
  EXPECT_EQ(reader.stats().points, 50u + 51u + 52u);
  EXPECT_TRUE(reader.stats().indexed);
  EXPECT_TRUE(reader.warnings().empty());
}

TEST_P(BagRoundTrip, WholeStreamsOfOneTopic) {
  const std::string path = TempPath("streams.bag");
  WriteAll(path, GetParam());
  const std::vector<ImuSample> imu = ReadImuStream(path, "/livox/imu", kStandardGravity);
  ASSERT_EQ(imu.size(), 60u);
  EXPECT_LT((imu[7].acc - MakeImu(kT0 + 0.035, 7).acc).norm(), 1e-9);
  const std::vector<StampedPose> poses = ReadPoseStream(path, "/gt_poses");
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_EQ(poses[2].p, Eigen::Vector3d(2, 4, -1));
  EXPECT_THROW(ReadPoseStream(path, "/missing"), IoError);
  std::vector<std::string> warnings;
  ReadPoseStream(path, "/gt_poses", &warnings);
  EXPECT_TRUE(warnings.empty());
}

// What the reader warns of while it reads one stream whole reaches the caller: one pose
// stamped 500 s off its record time is dropped, and said so.
TEST(BagRoundtrip, StreamReadersHandBackTheReadersWarnings) {
  const std::string path = TempPath("pose_outlier.bag");
  constexpr double kStart = 1600000000.0;
  {
    BagWriter w(path);
    for (int i = 0; i < 50; ++i) {
      StampedPose pose;
      pose.time = kStart + 0.1 * i;
      if (i == 20) {
        w.RecordNextAt(pose.time);
        pose.time += 500.0;
      }
      w.WritePose("/gt_poses", pose, "map");
    }
  }
  std::vector<std::string> warnings;
  EXPECT_EQ(ReadPoseStream(path, "/gt_poses", &warnings).size(), 49u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("/gt_poses"), std::string::npos) << warnings[0];
  EXPECT_THROW(ReadImuStream(TempPath("absent.bag"), "/livox/imu", 1.0), IoError);
}

TEST_P(BagRoundTrip, PointCloud2ComesBackEqual) {
  const std::string path = TempPath("pc2.bag");
  WriteAll(path, GetParam());
  BagReaderParams params;
  params.lidar_topic = "/velodyne_points";
  params.lidar_format = LidarFormat::kPointCloud2;
  params.imu_topic = "";
  BagReader reader(path, params);
  BagMessage msg;
  int scans = 0;
  while (reader.Next(&msg)) {
    ASSERT_EQ(msg.kind, BagMessageKind::kLidar);
    ExpectScanEq(MakeScan(kT0 + 0.1 * scans, 40 + scans), msg.scan, false);
    ++scans;
  }
  EXPECT_EQ(scans, 3);
}

TEST_P(BagRoundTrip, WindowSelectsByTime) {
  const std::string path = TempPath("win.bag");
  WriteAll(path, GetParam());
  BagReaderParams params;
  params.lidar_topic = "";
  params.start = 0.0975;
  params.duration = 0.055;  // ends between samples: no rounding question at the edge
  BagReader reader(path, params);
  BagMessage msg;
  int n = 0;
  while (reader.Next(&msg)) {
    EXPECT_GE(msg.imu.time, kT0 + 0.0975);
    EXPECT_LE(msg.imu.time, kT0 + 0.1525);
    ++n;
  }
  EXPECT_EQ(n, 11);  // samples 20 .. 30 (0.100 s .. 0.150 s)
}

// input.lidar_time_offset moves every LiDAR time (scan and points) onto the IMU's clock and
// leaves the IMU alone.
TEST_P(BagRoundTrip, LidarTimeOffsetShiftsTheScansOnly) {
  const std::string path = TempPath("offset.bag");
  WriteAll(path, GetParam());
  BagReaderParams params;
  params.imu_acc_scale = kStandardGravity;
  params.lidar_time_offset = -0.0125;
  BagReader reader(path, params);
  BagMessage msg;
  int imu = 0, scans = 0;
  while (reader.Next(&msg)) {
    if (msg.kind == BagMessageKind::kImu) {
      EXPECT_NEAR(msg.imu.time, kT0 + 0.005 * imu++, 1e-6);
    } else if (msg.kind == BagMessageKind::kLidar) {
      LidarScan want = MakeScan(kT0 + 0.1 * scans, 50 + scans);
      want.time_begin -= 0.0125;
      want.time_end -= 0.0125;
      for (LidarPoint& p : want.points) p.time -= 0.0125;
      ExpectScanEq(want, msg.scan, true);
      ++scans;
    }
  }
  EXPECT_EQ(imu, 60);
  EXPECT_EQ(scans, 3);
}

INSTANTIATE_TEST_SUITE_P(Compression, BagRoundTrip,
                         ::testing::Values(BagCompression::kNone, BagCompression::kBz2,
                                           BagCompression::kLz4));

TEST(BagWriter, RejectsBadTimesAndPaths) {
  EXPECT_THROW(BagWriter("/nonexistent-dir/x.bag"), IoError);
  BagWriter w(TempPath("t.bag"));
  EXPECT_THROW(w.WriteImu("/imu", MakeImu(0.0, 0), "imu"), IoError);
  LidarScan scan = MakeScan(kT0, 3);
  scan.points[1].time = kT0 - 1.0;  // before time_begin: no uint32 offset for it
  EXPECT_THROW(w.WriteLivox("/livox/lidar", scan, "livox"), IoError);
  w.Close();
  EXPECT_THROW(w.WriteImu("/imu", MakeImu(kT0, 0), "imu"), IoError);
}

}  // namespace
}  // namespace ealio::io
