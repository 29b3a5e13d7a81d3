#include "io/cloud_folder.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/io_error.h"
#include "io/pcd.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

namespace fs = std::filesystem;

// A fresh, empty folder for the running test.
std::string Folder() {
  const std::string dir = testing::TempPath("clouds");
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteCloud(const std::string& path, int n, float offset = 0.0f) {
  std::vector<PcdPoint> points(n);
  for (int i = 0; i < n; ++i) points[i].p = Eigen::Vector3f(offset + i, 2.0f * i, 1.0f);
  WritePcd(path, points);
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::vector<BagMessage> ReadAll(CloudFolderReader* reader) {
  std::vector<BagMessage> out;
  BagMessage msg;
  while (reader->Next(&msg)) out.push_back(msg);
  return out;
}

IoErrorCode OpenError(const std::string& dir, const CloudFolderParams& params = {}) {
  try {
    CloudFolderReader reader(dir, params);
  } catch (const IoError& e) {
    return e.code();
  }
  ADD_FAILURE() << "no error opening " << dir;
  return IoErrorCode::kCorrupt;
}

TEST(CloudFolder, ReadsCloudsInNameOrderWithTimesTxt) {
  const std::string dir = Folder();
  WriteCloud(dir + "/b.pcd", 3, 10.0f);
  WriteCloud(dir + "/a.pcd", 2);
  WriteText(dir + "/times.txt", "100.5\n101.0 extra columns are ignored\n");
  WriteText(dir + "/notes.txt", "not a cloud");
  CloudFolderReader reader(dir, {});
  ASSERT_EQ(reader.files().size(), 2u);
  const std::vector<BagMessage> msgs = ReadAll(&reader);
  ASSERT_EQ(msgs.size(), 2u);
  EXPECT_EQ(msgs[0].kind, BagMessageKind::kLidar);
  EXPECT_EQ(msgs[0].scan.points.size(), 2u);  // a.pcd first
  EXPECT_DOUBLE_EQ(msgs[0].scan.time_end, 100.5);
  EXPECT_EQ(msgs[1].scan.points.size(), 3u);
  EXPECT_DOUBLE_EQ(msgs[1].scan.points[0].time, 101.0);  // no time field: at the stamp
  EXPECT_FLOAT_EQ(msgs[1].scan.points[2].p_lidar.x(), 12.0f);
  EXPECT_EQ(reader.stats().scans, 2u);
  EXPECT_EQ(reader.stats().scans_without_point_time, 2u);
  EXPECT_TRUE(reader.warnings().empty());
}

TEST(CloudFolder, TakesStampsFromFileNamesAndKittiBins) {
  const std::string dir = Folder();
  WriteCloud(dir + "/1630000000.250000.pcd", 2);
  WriteCloud(dir + "/1630000000750000000.pcd", 2);  // nanoseconds
  CloudFolderReader named(dir, {});
  const std::vector<BagMessage> msgs = ReadAll(&named);
  ASSERT_EQ(msgs.size(), 2u);
  EXPECT_NEAR(msgs[0].stamp, 1630000000.25, 1e-6);
  EXPECT_NEAR(msgs[1].stamp, 1630000000.75, 1e-6);

  // KITTI: velodyne/000000.bin beside ../times.txt.
  const std::string seq = Folder();
  fs::create_directories(seq + "/velodyne");
  const float points[] = {1, 2, 3, 0.5f, 4, 5, 6, 0.25f};
  for (const char* name : {"/velodyne/000000.bin", "/velodyne/000001.bin"}) {
    std::ofstream(seq + name, std::ios::binary)
        .write(reinterpret_cast<const char*>(points), sizeof(points));
  }
  WriteText(seq + "/times.txt", "0.000000e+00\n1.038e-01\n");
  CloudFolderReader kitti(seq + "/velodyne", {});
  const std::vector<BagMessage> k = ReadAll(&kitti);
  ASSERT_EQ(k.size(), 2u);
  ASSERT_EQ(k[1].scan.points.size(), 2u);
  EXPECT_FLOAT_EQ(k[1].scan.points[1].p_lidar.z(), 6.0f);
  EXPECT_FLOAT_EQ(k[1].scan.points[1].intensity, 0.25f);
  EXPECT_DOUBLE_EQ(k[1].stamp, 0.1038);
}

TEST(CloudFolder, MergesAnImuCsvInTimeOrder) {
  const std::string dir = Folder();
  WriteCloud(dir + "/0.pcd", 2);
  WriteCloud(dir + "/1.pcd", 2);
  WriteText(dir + "/times.txt", "1.0\n2.0\n");
  const std::string imu = testing::TempPath("imu.csv");
  WriteText(imu,
            "t,wx,wy,wz,ax,ay,az\n0.5,0,0,0.1,0,0,1\n1.5, 0, 0, 0.2, 0, 0, 1 # comment\n"
            "2.5 0 0 0.3 0 0 1\n");
  CloudFolderParams params;
  params.imu_csv = imu;
  params.imu_acc_scale = kStandardGravity;
  CloudFolderReader reader(dir, params);
  const std::vector<BagMessage> msgs = ReadAll(&reader);
  ASSERT_EQ(msgs.size(), 5u);
  const BagMessageKind kinds[] = {BagMessageKind::kImu, BagMessageKind::kLidar,
                                  BagMessageKind::kImu, BagMessageKind::kLidar,
                                  BagMessageKind::kImu};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(msgs[i].kind, kinds[i]) << i;
  EXPECT_DOUBLE_EQ(msgs[2].imu.gyro.z(), 0.2);
  EXPECT_DOUBLE_EQ(msgs[2].imu.acc.z(), kStandardGravity);

  params.start = 0.8;  // after the first stamp (the IMU's, 0.5 s)
  params.duration = 1.0;
  CloudFolderReader window(dir, params);
  const std::vector<BagMessage> w = ReadAll(&window);
  // [1.3, 2.3] s: the IMU sample at 1.5 s and the scan at 2.0 s.
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].kind, BagMessageKind::kImu);
  EXPECT_DOUBLE_EQ(w[1].stamp, 2.0);
}

TEST(CloudFolder, SkipsBadCloudsWithAWarningNamingThem) {
  const std::string dir = Folder();
  WriteCloud(dir + "/0.pcd", 3);
  WriteText(dir + "/1.pcd", "this is not a point cloud\n");
  std::vector<PcdPoint> nan_points(3);
  nan_points[1].p.x() = std::numeric_limits<float>::quiet_NaN();
  WritePcd(dir + "/2.pcd", nan_points);
  std::vector<PcdPoint> all_nan(2);
  for (PcdPoint& p : all_nan) p.p.y() = std::numeric_limits<float>::infinity();
  WritePcd(dir + "/3.pcd", all_nan);
  WriteCloud(dir + "/4.pcd", 3);  // stamped before 2.pcd
  WriteText(dir + "/times.txt", "1\n2\n3\n4\n2.5\n");
  CloudFolderReader reader(dir, {});
  const std::vector<BagMessage> msgs = ReadAll(&reader);
  ASSERT_EQ(msgs.size(), 2u);  // 0.pcd and 2.pcd
  EXPECT_EQ(msgs[1].scan.points.size(), 2u);
  EXPECT_EQ(reader.stats().points_dropped_nonfinite, 3u);  // 1 + 2
  EXPECT_EQ(reader.stats().messages_skipped, 2u);
  EXPECT_EQ(reader.stats().stamps_dropped, 1u);
  const std::vector<std::string>& w = reader.warnings();
  ASSERT_EQ(w.size(), 5u);
  EXPECT_NE(w[0].find("1.pcd"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("2.pcd: 1 non-finite points dropped"), std::string::npos) << w[1];
  EXPECT_NE(w[2].find("3.pcd: 2 non-finite points dropped"), std::string::npos) << w[2];
  EXPECT_NE(w[3].find("3.pcd: no finite point; cloud skipped"), std::string::npos) << w[3];
  EXPECT_NE(w[4].find("4.pcd: stamp 2.5 is not after"), std::string::npos) << w[4];
}

TEST(CloudFolder, BadFoldersAndStampsAreOneClearError) {
  EXPECT_EQ(OpenError(testing::TempPath("no_such_folder")), IoErrorCode::kFileMissing);
  const std::string empty = Folder();
  EXPECT_EQ(OpenError(empty), IoErrorCode::kFileMissing);

  const std::string unstamped = Folder();
  WriteCloud(unstamped + "/scan_000.pcd", 2);
  try {
    CloudFolderReader reader(unstamped, {});
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kBadFormat);
    EXPECT_NE(std::string(e.what()).find("scan_000.pcd: no stamp"), std::string::npos) << e.what();
  }
  WriteText(unstamped + "/times.txt", "1.0\n2.0\n");  // two stamps, one cloud
  EXPECT_EQ(OpenError(unstamped), IoErrorCode::kBadFormat);
  WriteText(unstamped + "/times.txt", "one\n");
  EXPECT_EQ(OpenError(unstamped), IoErrorCode::kBadFormat);

  WriteText(unstamped + "/times.txt", "1.0\n");
  CloudFolderParams params;
  params.imu_csv = testing::TempPath("missing.csv");
  EXPECT_EQ(OpenError(unstamped, params), IoErrorCode::kFileMissing);
  params.imu_csv = testing::TempPath("short.csv");
  WriteText(params.imu_csv, "0.1 0 0 0 0 0 9.8\n0.2 0 0 0 0 9.8\n");
  try {
    CloudFolderReader reader(unstamped, params);
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kBadFormat);
    EXPECT_NE(std::string(e.what()).find("short.csv:2: expected 7 numbers"), std::string::npos)
        << e.what();
  }
}

TEST(CloudFolder, TruncatedKittiBinIsSkippedWithAWarning) {
  const std::string dir = Folder();
  const float points[] = {1, 2, 3, 0.5f, 4, 5};  // a point and a half
  std::ofstream(dir + "/000000.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(points), sizeof(points));
  WriteText(dir + "/times.txt", "0.0\n");
  CloudFolderReader reader(dir, {});
  BagMessage msg;
  EXPECT_FALSE(reader.Next(&msg));
  ASSERT_EQ(reader.warnings().size(), 1u);
  EXPECT_NE(reader.warnings()[0].find("000000.bin: 24 bytes"), std::string::npos)
      << reader.warnings()[0];
}

}  // namespace
}  // namespace ealio::io
