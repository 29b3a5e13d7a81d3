// The optional per-point `time` field of PCD maps.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "io/pcd.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

TEST(PcdTime, RoundTripsAsFloat64BesideXyzIntensity) {
  const std::string path = testing::TempPath("timed.pcd");
  std::vector<PcdPoint> points;
  for (int i = 0; i < 50; ++i) {
    PcdPoint q;
    q.p = Eigen::Vector3f(0.1f * i, -2.0f, 3.5f + i);
    q.intensity = 0.01f * i;
    q.time = 1666000000.123456 + 0.1 * i;  // epoch seconds: needs float64
    points.push_back(q);
  }
  WritePcd(path, points, /*with_time=*/true);
  std::ifstream in(path);
  std::string header((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(header.find("FIELDS x y z intensity time"), std::string::npos);
  EXPECT_NE(header.find("SIZE 4 4 4 4 8"), std::string::npos);
  EXPECT_NE(header.find("DATA binary"), std::string::npos);
  const auto back = ReadPcd(path);
  ASSERT_EQ(back.size(), points.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].p, points[i].p);
    EXPECT_EQ(back[i].intensity, points[i].intensity);
    EXPECT_EQ(back[i].time, points[i].time);
  }
}

TEST(PcdTime, AbsentIsNaNAndFloat32IsRead) {
  const std::string plain = testing::TempPath("plain.pcd");
  WritePcd(plain, std::vector<PcdPoint>{PcdPoint{}});
  ASSERT_EQ(ReadPcd(plain).size(), 1u);
  EXPECT_TRUE(std::isnan(ReadPcd(plain)[0].time));
  const std::string ascii = testing::TempPath("ascii_time.pcd");
  std::ofstream(ascii) << "VERSION .7\nFIELDS x y z time\nSIZE 4 4 4 4\nTYPE F F F F\n"
                          "COUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                          "POINTS 2\nDATA ascii\n1 2 3 4.5\n5 6 7 8.25\n";
  const auto back = ReadPcd(ascii);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].time, 8.25);
  EXPECT_EQ(back[1].intensity, 0.0f);
  // An empty map written with time is still a valid file.
  const std::string empty = testing::TempPath("empty_timed.pcd");
  WritePcd(empty, std::vector<PcdPoint>{}, /*with_time=*/true);
  EXPECT_TRUE(ReadPcd(empty).empty());
}

}  // namespace
}  // namespace ealio::io
