#include "io/pcd.h"

#include <fstream>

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
