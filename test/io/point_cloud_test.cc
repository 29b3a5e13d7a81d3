#include "io/point_cloud.h"

#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "io/io_error.h"

namespace ealio::io {
namespace {

constexpr double kStamp = 1600000000.0;

// A cloud of 4 points with x y z float32 at 0/4/8, one time field at `time_offset`, and
// `step` bytes per point (padding after the fields when step is large).
template <typename T>
RawCloud MakeCloud(const std::string& time_name, FieldType type, const T* times, std::uint32_t step,
                   bool big_endian = false) {
  RawCloud c;
  c.stamp = kStamp;
  c.width = 4;
  c.point_step = step;
  c.row_step = step * c.width;
  c.is_bigendian = big_endian;
  c.fields = {{"x", 0, FieldType::kFloat32, 1},
              {"y", 4, FieldType::kFloat32, 1},
              {"z", 8, FieldType::kFloat32, 1},
              {"intensity", 16, FieldType::kUint8, 1}};
  if (!time_name.empty()) c.fields.push_back({time_name, 24, type, 1});
  c.data.assign(c.row_step, 0);
  for (std::uint32_t i = 0; i < c.width; ++i) {
    std::uint8_t* p = c.data.data() + i * step;
    const float xyz[3] = {1.0f + i, 2.0f, 3.0f};
    std::memcpy(p, xyz, sizeof(xyz));
    p[16] = static_cast<std::uint8_t>(10 * i);
    if (times && 24 + sizeof(T) <= step) std::memcpy(p + 24, &times[i], sizeof(T));
    if (big_endian) {
      for (int f = 0; f < 3; ++f) std::reverse(p + 4 * f, p + 4 * f + 4);
      if (times) std::reverse(p + 24, p + 24 + sizeof(T));
    }
  }
  return c;
}

void ExpectTimes(const LidarScan& scan, const double* want) {
  ASSERT_EQ(scan.points.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(scan.points[i].time, want[i], 1e-6) << i;
    EXPECT_EQ(scan.points[i].p_lidar.x(), 1.0f + i);
    EXPECT_EQ(scan.points[i].intensity, 10.0f * i);
  }
}

TEST(PointCloud, EachTimeConventionInAPaddedLayout) {
  const double want[4] = {kStamp, kStamp + 0.025, kStamp + 0.05, kStamp + 0.075};
  CloudDecodeStats stats;
  const float velodyne[4] = {0.0f, 0.025f, 0.05f, 0.075f};
  ExpectTimes(DecodeCloud(MakeCloud("time", FieldType::kFloat32, velodyne, 48), {}, "v", &stats),
              want);
  EXPECT_EQ(stats.time_field, "time");
  const std::uint32_t ns[4] = {0, 25000000, 50000000, 75000000};
  ExpectTimes(DecodeCloud(MakeCloud("t", FieldType::kUint32, ns, 32), {}, "o", &stats), want);
  EXPECT_EQ(stats.time_field, "t");
  ExpectTimes(DecodeCloud(MakeCloud("offset_time", FieldType::kUint32, ns, 28), {}, "l", &stats),
              want);
  const double abs[4] = {want[0], want[1], want[2], want[3]};
  ExpectTimes(DecodeCloud(MakeCloud("timestamp", FieldType::kFloat64, abs, 40), {}, "h", &stats),
              want);
  EXPECT_TRUE(stats.has_point_time);
  CloudDecodeParams custom;
  custom.time = TimeConvention::kCustom;
  custom.time_field = "t";
  custom.time_scale = 1e-9;
  const LidarScan scan =
      DecodeCloud(MakeCloud("t", FieldType::kUint32, ns, 32), custom, "c", &stats);
  ExpectTimes(scan, want);
  EXPECT_NEAR(scan.time_end, want[3], 1e-6);
}

TEST(PointCloud, BigEndianIsSwapped) {
  const float velodyne[4] = {0.0f, 0.025f, 0.05f, 0.075f};
  const double want[4] = {kStamp, kStamp + 0.025, kStamp + 0.05, kStamp + 0.075};
  ExpectTimes(
      DecodeCloud(MakeCloud("time", FieldType::kFloat32, velodyne, 32, true), {}, "b", nullptr),
      want);
}

TEST(PointCloud, NoTimeFieldIsInstantaneous) {
  CloudDecodeStats stats;
  const LidarScan scan =
      DecodeCloud(MakeCloud<float>("", FieldType::kFloat32, nullptr, 20), {}, "n", &stats);
  EXPECT_FALSE(stats.has_point_time);
  EXPECT_EQ(scan.time_begin, kStamp);
  EXPECT_EQ(scan.time_end, kStamp);
}

void ExpectBad(const RawCloud& c, const std::string& needle) {
  try {
    DecodeCloud(c, {}, "cloud 7", nullptr);
    FAIL() << "no error, wanted " << needle;
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kBadMessage);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cloud 7"), std::string::npos);
  }
}

// A time field in another unit than its convention's (nanoseconds in a seconds field) or a
// float32 holding absolute seconds (128 s steps) is a bad message naming the field, not a
// scan timed somewhere else.
TEST(PointCloud, TimeFieldsInTheWrongUnitOrTypeAreBadMessages) {
  const float ns_as_seconds[4] = {0.0f, 2.5e7f, 5e7f, 7.5e7f};
  ExpectBad(MakeCloud("time", FieldType::kFloat32, ns_as_seconds, 32), "nanoseconds?");
  const double absolute_ns[4] = {kStamp * 1e9, kStamp * 1e9, kStamp * 1e9, kStamp * 1e9};
  ExpectBad(MakeCloud("timestamp", FieldType::kFloat64, absolute_ns, 40), "time field 'timestamp'");
  const float absolute_float[4] = {static_cast<float>(kStamp), static_cast<float>(kStamp),
                                   static_cast<float>(kStamp), static_cast<float>(kStamp)};
  ExpectBad(MakeCloud("timestamp", FieldType::kFloat32, absolute_float, 32), "must be float64");
  // One point's time broken is not a wrong unit: it is left to the reader's outlier check.
  const float one_bad[4] = {0.0f, 0.025f, 5e7f, 0.075f};
  EXPECT_EQ(DecodeCloud(MakeCloud("time", FieldType::kFloat32, one_bad, 32), {}, "c", nullptr)
                .points.size(),
            4u);
}

// A convention set for the wrong driver names the field it wanted and the fields there are.
TEST(PointCloud, AMissingConventionFieldNamesWhatTheCloudHas) {
  const float velodyne[4] = {0.0f, 0.025f, 0.05f, 0.075f};
  CloudDecodeParams ouster;
  ouster.time = TimeConvention::kOuster;
  try {
    DecodeCloud(MakeCloud("time", FieldType::kFloat32, velodyne, 32), ouster, "cloud 3", nullptr);
    FAIL() << "no error";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("wants the field 't'"), std::string::npos) << what;
    EXPECT_NE(what.find("x, y, z, intensity, time"), std::string::npos) << what;
  }
}

TEST(PointCloud, BadLayoutsThrow) {
  const float t[4] = {0, 0, 0, 0};
  RawCloud c = MakeCloud("time", FieldType::kFloat32, t, 32);
  c.fields.erase(c.fields.begin() + 2);
  ExpectBad(c, "no 'z'");
  const std::uint32_t u[4] = {0, 0, 0, 0};
  ExpectBad(MakeCloud("time", FieldType::kUint32, u, 32), "unsupported datatype");
  c = MakeCloud("time", FieldType::kFloat32, t, 32);
  c.data.resize(c.data.size() - 1);
  ExpectBad(c, "layout needs");
  c = MakeCloud("time", FieldType::kFloat32, t, 26);  // time field at 24..28 > 26
  ExpectBad(c, "outside point_step");
  c = MakeCloud("time", FieldType::kFloat32, t, 32);
  c.fields[0].type = static_cast<FieldType>(42);
  ExpectBad(c, "unknown datatype");
}

TEST(PointCloud, NonFiniteDroppedAndCounted) {
  const float t[4] = {0, 0.01f, 0.02f, 0.03f};
  RawCloud c = MakeCloud("time", FieldType::kFloat32, t, 32);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(c.data.data() + 32 + 4, &nan, 4);
  CloudDecodeStats stats;
  EXPECT_EQ(DecodeCloud(c, {}, "x", &stats).points.size(), 3u);
  EXPECT_EQ(stats.points_dropped_nonfinite, 1u);
}

TEST(PointCloud, VelodyneEncodingDecodesBack) {
  LidarScan scan;
  scan.time_begin = kStamp;
  for (int i = 0; i < 5; ++i) {
    LidarPoint p;
    p.p_lidar = Eigen::Vector3f(i, -i, 0.5f);
    p.time = kStamp + 0.01 * i;
    p.line = static_cast<std::uint8_t>(i);
    p.intensity = 3.0f * i;
    scan.points.push_back(p);
  }
  const LidarScan back = DecodeCloud(EncodeVelodyneCloud(scan, "velodyne"), {}, "v", nullptr);
  ASSERT_EQ(back.points.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(back.points[i].p_lidar, scan.points[i].p_lidar);
    EXPECT_EQ(back.points[i].line, i);
    EXPECT_NEAR(back.points[i].time, scan.points[i].time, 1e-6);
  }
}

}  // namespace
}  // namespace ealio::io
