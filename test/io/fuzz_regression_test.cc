// Inputs the fuzz targets (fuzz/) found to crash, hang or mislead the readers, each reduced to
// the field that did it: every one now gives an IoError or a scan that keeps its promises.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "io/bag_reader.h"
#include "io/bag_writer.h"
#include "io/io_error.h"
#include "io/livox_message.h"
#include "io/message_decode.h"
#include "io/point_cloud.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

using testing::MakeImu;
using testing::MakeScan;
using testing::Outcome;
using testing::ReadAll;
using testing::ReadBytes;
using testing::TempPath;
using testing::WriteBytes;

constexpr double kT0 = 1600000000.0;

// x y z float32, a `ring` field of `type` at 12 and a float32 `time` at 16.
RawCloud RingCloud(FieldType ring_type, double ring, float time = 0.01f) {
  RawCloud c;
  c.stamp = kT0;
  c.width = 1;
  c.point_step = 24;
  c.row_step = 24;
  c.fields = {{"x", 0, FieldType::kFloat32, 1},
              {"y", 4, FieldType::kFloat32, 1},
              {"z", 8, FieldType::kFloat32, 1},
              {"ring", 12, ring_type, 1},
              {"time", 16, FieldType::kFloat32, 1}};
  c.data.assign(24, 0);
  const float xyz[3] = {1.0f, 2.0f, 3.0f};
  std::memcpy(c.data.data(), xyz, sizeof(xyz));
  if (ring_type == FieldType::kUint16) {
    const auto v = static_cast<std::uint16_t>(ring);
    std::memcpy(c.data.data() + 12, &v, sizeof(v));
  } else {
    const auto v = static_cast<float>(ring);
    std::memcpy(c.data.data() + 12, &v, sizeof(v));
  }
  std::memcpy(c.data.data() + 16, &time, sizeof(time));
  return c;
}

// fuzz_bag_reader: an IMU message of no bytes reached ROS's stream with a null buffer, which
// advances the null pointer before it checks the length (UBSan: pointer-overflow).
TEST(FuzzRegression, AnEmptyMessageIsCorruptNotUndefined) {
  std::vector<std::uint8_t> empty;
  try {
    DecodeImu(empty, 1.0, "topic /imu");
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kCorrupt);
    EXPECT_NE(std::string(e.what()).find("empty message"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DecodePose(empty, "topic /gt"), IoError);
}

// fuzz_pointcloud2: a ring of 3488 was cast to the point's one-byte line, which is undefined
// behaviour (UBSan: float-cast-overflow).
TEST(FuzzRegression, RingOutsideALineNumberIsABadMessage) {
  for (const auto& [type, ring] : {std::pair{FieldType::kUint16, 3488.0},
                                   {FieldType::kFloat32, -1.0},
                                   {FieldType::kFloat32, 256.0},
                                   {FieldType::kFloat32, std::nan("")}}) {
    try {
      DecodeCloud(RingCloud(type, ring), {}, "cloud 7", nullptr);
      ADD_FAILURE() << "ring " << ring << " accepted";
    } catch (const IoError& e) {
      EXPECT_EQ(e.code(), IoErrorCode::kBadMessage);
      EXPECT_NE(std::string(e.what()).find("cloud 7: field 'ring'"), std::string::npos) << e.what();
    }
  }
  const LidarScan scan = DecodeCloud(RingCloud(FieldType::kFloat32, 255.0), {}, "c", nullptr);
  ASSERT_EQ(scan.points.size(), 1u);
  EXPECT_EQ(scan.points[0].line, 255);
}

// A point whose time is NaN had finite coordinates and so was kept, with a NaN time that
// lay outside [time_begin, time_end]. It is now dropped like a NaN coordinate.
TEST(FuzzRegression, NonFinitePointTimeIsDroppedAndCounted) {
  CloudDecodeStats stats;
  const LidarScan scan = DecodeCloud(
      RingCloud(FieldType::kUint16, 3, std::numeric_limits<float>::quiet_NaN()), {}, "c", &stats);
  EXPECT_TRUE(scan.points.empty());
  EXPECT_EQ(stats.points_dropped_nonfinite, 1u);
  EXPECT_EQ(scan.time_begin, kT0);
  EXPECT_EQ(scan.time_end, kT0);
}

// fuzz_pointcloud2 timeout: a 294-byte message with width 0 and height 805306370 spent
// seconds walking empty rows, for each time convention.
TEST(FuzzRegression, ZeroWidthCloudWithHugeHeightIsEmpty) {
  RawCloud c = RingCloud(FieldType::kUint16, 3);
  c.width = 0;
  c.height = std::numeric_limits<std::uint32_t>::max();
  c.row_step = 0;
  c.data.clear();
  CloudDecodeStats stats;
  const LidarScan scan = DecodeCloud(c, {}, "c", &stats);
  EXPECT_TRUE(scan.points.empty());
  EXPECT_EQ(stats.points_dropped_nonfinite, 0u);
}

// A CustomMsg timebase within 2^32 ns of 2^64 made timebase + offset_time wrap around, so
// points came out before the scan's start.
TEST(FuzzRegression, LivoxTimebaseThatWouldWrapIsABadMessage) {
  LivoxCloud cloud;
  cloud.timebase = std::numeric_limits<std::uint64_t>::max() - 255;
  cloud.point_num = 1;
  cloud.points.resize(1);
  cloud.points[0].offset_time = 1000;
  try {
    DecodeLivoxCloud(cloud, "scan 3", nullptr);
    ADD_FAILURE() << "accepted";
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kBadMessage);
    EXPECT_NE(std::string(e.what()).find("scan 3: CustomMsg timebase"), std::string::npos);
  }
  cloud.timebase = std::numeric_limits<std::uint64_t>::max() -
                   std::numeric_limits<std::uint32_t>::max();  // the largest that cannot wrap
  cloud.points[0].offset_time = std::numeric_limits<std::uint32_t>::max();
  const LidarScan scan = DecodeLivoxCloud(cloud, "scan 3", nullptr);
  ASSERT_EQ(scan.points.size(), 1u);
  EXPECT_GE(scan.points[0].time, scan.time_begin);
}

// The top-level records of a bag: where each starts, its op, and where its data lies.
struct Record {
  size_t offset = 0;
  char op = 0;
  size_t data_pos = 0;
  std::uint32_t data_len = 0;
};

std::vector<Record> TopLevelRecords(const std::vector<char>& b) {
  std::vector<Record> out;
  size_t pos = 13;  // after "#ROSBAG V2.0\n"
  while (pos + 8 <= b.size()) {
    std::uint32_t header_len = 0, data_len = 0;
    std::memcpy(&header_len, &b[pos], 4);
    std::memcpy(&data_len, &b[pos + 4 + header_len], 4);
    const std::string header(&b[pos + 4], header_len);
    const auto op = header.find("op=");
    out.push_back(
        {pos, op == std::string::npos ? '\0' : header[op + 3], pos + 8 + header_len, data_len});
    pos += 8 + header_len + data_len;
  }
  return out;
}

std::string SmallBag(BagCompression compression) {
  const std::string path = TempPath("small.bag");
  BagWriter w(path, compression);
  for (int i = 0; i < 40; ++i) {
    w.WriteImu("/livox/imu", MakeImu(kT0 + 0.005 * i, i), "imu");
    if (i % 10 == 9) w.WriteLivox("/livox/lidar", MakeScan(kT0 + 0.005 * i, 50), "livox");
  }
  return path;
}

// fuzz_bag_reader: one bit in the top byte of an index entry's chunk offset made rosbag read
// 16 MB past its chunk buffer (SEGV in rosbag::Bag::readHeaderFromBuffer). The index is now
// read and checked by ealio: an entry outside its chunk means no usable index, and the chunks
// are read in file order instead; an entry inside the chunk that is not a message record of
// its connection is damage that costs that one message.
TEST(FuzzRegression, DamagedIndexEntryIsNeverFollowedBlindly) {
  for (BagCompression c : {BagCompression::kNone, BagCompression::kLz4, BagCompression::kBz2}) {
    const auto good = ReadBytes(SmallBag(c));
    ASSERT_EQ(ReadAll(SmallBag(c)).messages, 44);
    for (const Record& r : TopLevelRecords(good)) {
      if (r.op != '\x04' || r.data_len < 12) continue;
      auto outside = good;
      outside[r.data_pos + 11] ^= 0x01;  // offset += 2^24: past the end of the chunk
      const std::string path = TempPath("outside.bag");
      WriteBytes(path, outside);
      const Outcome o = ReadAll(path);
      EXPECT_FALSE(o.threw) << static_cast<int>(c);
      EXPECT_FALSE(o.indexed);
      EXPECT_EQ(o.messages, 44);

      auto inside = good;
      inside[r.data_pos + 8] ^= 0x01;  // offset +/- 1: inside the chunk, not at a record
      WriteBytes(path, inside);
      const Outcome p = ReadAll(path);
      EXPECT_FALSE(p.threw) << static_cast<int>(c) << ": " << p.what;
      EXPECT_EQ(p.messages, 43) << static_cast<int>(c);
      break;
    }
  }
}

// A chunk announcing 4 GB uncompressed was allocated (and zero-filled) before decompressing:
// now it is corrupt, by index or by scan, without the allocation.
TEST(FuzzRegression, ChunkAnnouncingHugeSizeIsCorrupt) {
  for (BagCompression c : {BagCompression::kLz4, BagCompression::kBz2}) {
    auto bytes = ReadBytes(SmallBag(c));
    const std::string key = std::string("size=");
    auto it = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
    ASSERT_NE(it, bytes.end());
    std::memset(&*(it + key.size()), 0xff, 4);
    const std::string path = TempPath("huge.bag");
    WriteBytes(path, bytes);
    const Outcome o = ReadAll(path);
    EXPECT_TRUE(o.threw) << static_cast<int>(c);
    EXPECT_EQ(o.code, IoErrorCode::kCorrupt);
  }
}

}  // namespace
}  // namespace ealio::io
