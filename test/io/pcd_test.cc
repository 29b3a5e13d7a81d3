#include "io/pcd.h"

#include <cmath>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "io/io_error.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

TEST(Pcd, BinaryRoundTrip) {
  const std::string path = testing::TempPath("map.pcd");
  const LidarScan scan = testing::MakeScan(10.0, 100);
  WritePcd(path, scan);
  std::ifstream in(path);
  std::string header((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(header.find("DATA binary"), std::string::npos);
  const auto back = ReadPcd(path);
  ASSERT_EQ(back.size(), scan.points.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].p, scan.points[i].p_lidar);
    EXPECT_EQ(back[i].intensity, scan.points[i].intensity);
  }
}

// More points than one write block, streamed: read back by PCL, every field and the order.
TEST(Pcd, StreamedPointsWithTimesReadBack) {
  const std::string path = testing::TempPath("streamed.pcd");
  const std::size_t n = 40000;
  std::vector<PcdPoint> points(n);
  for (std::size_t i = 0; i < n; ++i) {
    points[i].p = Eigen::Vector3f(0.5f * i, -0.25f * i, 1e-3f * i);
    points[i].intensity = 0.01f * static_cast<float>(i % 100);
    points[i].time = i % 7 == 0 ? std::numeric_limits<double>::quiet_NaN() : 1.7e9 + 0.001 * i;
  }
  PcdStreamWriter writer(path, n);
  for (const PcdPoint& q : points) writer.Add(q);
  writer.Close();
  const std::vector<PcdPoint> back = ReadPcd(path);
  ASSERT_EQ(back.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(back[i].p, points[i].p) << i;
    ASSERT_EQ(back[i].intensity, points[i].intensity) << i;
    if (std::isnan(points[i].time)) {
      ASSERT_TRUE(std::isnan(back[i].time)) << i;
    } else {
      ASSERT_EQ(back[i].time, points[i].time) << i;
    }
  }
}

TEST(Pcd, StreamWriterRefusesAWrongCountAndAnUnwritablePath) {
  const std::string path = testing::TempPath("short.pcd");
  PcdStreamWriter writer(path, 3);
  writer.Add(PcdPoint());
  EXPECT_THROW(writer.Close(), IoError);
  EXPECT_THROW(PcdStreamWriter(testing::TempPath("no_such_dir") + "/x/map.pcd", 1), IoError);
}

TEST(Pcd, EmptyMapIsAValidFile) {
  const std::string path = testing::TempPath("empty.pcd");
  WritePcd(path, std::vector<PcdPoint>{});
  EXPECT_TRUE(ReadPcd(path).empty());
}

TEST(Pcd, BadInputThrows) {
  EXPECT_THROW(ReadPcd(testing::TempPath("missing.pcd")), IoError);
  const std::string path = testing::TempPath("garbage.pcd");
  std::ofstream(path) << "this is not a point cloud\n";
  try {
    ReadPcd(path);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kBadFormat);
  }
  EXPECT_THROW(WritePcd("/nonexistent-dir/m.pcd", std::vector<PcdPoint>{{}}), IoError);
}

}  // namespace
}  // namespace ealio::io
