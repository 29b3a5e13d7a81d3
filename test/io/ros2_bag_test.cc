// rosbag2 (SQLite folder, .db3, .mcap) written by BagWriter and read by BagReader: the same
// messages as through a ROS1 bag, the same window, bag_info, and the bad inputs.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/bag_info.h"
#include "io/bag_reader.h"
#include "io/bag_writer.h"
#include "io/io_error.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

namespace fs = std::filesystem;
using testing::MakeImu;
using testing::MakeScan;
using testing::Outcome;
using testing::ReadAll;
using testing::ReadBytes;
using testing::TempPath;
using testing::WriteBytes;

constexpr double kT0 = 1666000000.0;

// One second: Livox IMU at 200 Hz, Livox scans and Velodyne clouds at 10 Hz, poses at 50 Hz.
void WriteSequence(BagWriter& w) {
  for (int i = 0; i < 200; ++i) {
    const double t = kT0 + 0.005 * i;
    w.WriteImu("/livox/imu", MakeImu(t, i), "livox_imu", 1.0 / kStandardGravity);
    if (i % 4 == 0) {
      StampedPose p;
      p.time = t;
      p.p = Eigen::Vector3d(0.1 * i, -0.5, 2.0);
      p.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitZ()));
      w.WritePose("/gt_poses", p, "world");
    }
    if (i % 20 == 19) {
      w.WriteLivox("/livox/lidar", MakeScan(t - 0.095, 300), "livox_frame");
      w.WritePointCloud2("/velodyne_points", MakeScan(t - 0.09, 200), "velodyne");
    }
  }
}

struct Format {
  const char* name;
  BagFormat format;
  BagCompression compression;
  std::uint32_t chunk_bytes;
};

void PrintTo(const Format& f, std::ostream* os) { *os << f.name; }

std::string Write(const Format& f) {
  const std::string ext = f.format == BagFormat::kRos2Mcap ? ".mcap" : "";
  const std::string path = TempPath(std::string(f.name) + ext);
  fs::remove_all(path);
  BagWriter w(path, f.format, f.compression, f.chunk_bytes);
  WriteSequence(w);
  w.Close();
  return path;
}

BagReaderParams Params(bool velodyne = false) {
  BagReaderParams p;
  p.imu_acc_scale = kStandardGravity;
  p.gt_topic = "/gt_poses";
  if (velodyne) {
    p.lidar_topic = "/velodyne_points";
    p.lidar_format = LidarFormat::kPointCloud2;
  }
  return p;
}

std::vector<BagMessage> ReadMessages(const std::string& path, const BagReaderParams& params,
                                     BagStats* stats = nullptr) {
  BagReader reader(path, params);
  std::vector<BagMessage> out;
  BagMessage m;
  while (reader.Next(&m)) out.push_back(m);
  if (stats) *stats = reader.stats();
  return out;
}

void ExpectSame(const std::vector<BagMessage>& a, const std::vector<BagMessage>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("message " + std::to_string(i));
    ASSERT_EQ(a[i].kind, b[i].kind);
    EXPECT_EQ(a[i].topic, b[i].topic);
    EXPECT_EQ(a[i].stamp, b[i].stamp);
    EXPECT_EQ(a[i].imu.time, b[i].imu.time);
    EXPECT_EQ(a[i].imu.acc, b[i].imu.acc);
    EXPECT_EQ(a[i].imu.gyro, b[i].imu.gyro);
    EXPECT_EQ(a[i].pose.time, b[i].pose.time);
    EXPECT_EQ(a[i].pose.p, b[i].pose.p);
    EXPECT_EQ(a[i].pose.q.coeffs(), b[i].pose.q.coeffs());
    EXPECT_EQ(a[i].scan.time_begin, b[i].scan.time_begin);
    EXPECT_EQ(a[i].scan.time_end, b[i].scan.time_end);
    ASSERT_EQ(a[i].scan.points.size(), b[i].scan.points.size());
    for (size_t k = 0; k < a[i].scan.points.size(); ++k) {
      const LidarPoint& p = a[i].scan.points[k];
      const LidarPoint& q = b[i].scan.points[k];
      ASSERT_TRUE(p.p_lidar == q.p_lidar && p.time == q.time && p.intensity == q.intensity &&
                  p.tag == q.tag && p.line == q.line)
          << "point " << k;
    }
  }
}

class Ros2Formats : public ::testing::TestWithParam<Format> {};

TEST_P(Ros2Formats, GiveTheMessagesOfTheRos1Bag) {
  const std::string ros1 = Write({"ros1", BagFormat::kRos1, BagCompression::kNone, 0});
  const std::string ros2 = Write(GetParam());
  for (bool velodyne : {false, true}) {
    BagStats stats;
    const auto expected = ReadMessages(ros1, Params(velodyne));
    EXPECT_EQ(expected.size(), 200u + 50 + 10);
    ExpectSame(ReadMessages(ros2, Params(velodyne), &stats), expected);
    EXPECT_TRUE(stats.indexed);
  }
  BagReaderParams window = Params();
  window.start = 0.3;
  window.duration = 0.4;
  const auto expected = ReadMessages(ros1, window);
  EXPECT_LT(expected.size(), 150u);
  ExpectSame(ReadMessages(ros2, window), expected);
}

TEST_P(Ros2Formats, InfoLikeRos2BagInfo) {
  const std::string path = Write(GetParam());
  const BagInfo info = ReadBagInfo(path);
  const BagInfo ros1 = ReadBagInfo(Write({"ros1", BagFormat::kRos1, BagCompression::kNone, 0}));
  EXPECT_EQ(info.format,
            GetParam().format == BagFormat::kRos2Mcap ? "rosbag2 mcap" : "rosbag2 sqlite3");
  EXPECT_EQ(ros1.format, "ROS1 bag 2.0");
  EXPECT_EQ(info.begin, ros1.begin);
  EXPECT_EQ(info.end, ros1.end);
  EXPECT_EQ(info.messages, ros1.messages);
  EXPECT_GT(info.size_bytes, 10000u);
  ASSERT_EQ(info.topics.size(), 4u);
  const std::vector<std::string> types = {"geometry_msgs/msg/PoseStamped", "sensor_msgs/msg/Imu",
                                          "livox_ros_driver2/msg/CustomMsg",
                                          "sensor_msgs/msg/PointCloud2"};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(info.topics[i].topic, ros1.topics[i].topic);
    EXPECT_EQ(info.topics[i].type, types[i]);
    EXPECT_EQ(info.topics[i].serialization, "cdr");
    EXPECT_EQ(info.topics[i].count, ros1.topics[i].count);
    EXPECT_EQ(info.topics[i].points_max, ros1.topics[i].points_max);
  }
  EXPECT_EQ(info.topics[3].fields, ros1.topics[3].fields);
}

TEST_P(Ros2Formats, AMissingTopicListsTheBagsTopics) {
  const std::string path = Write(GetParam());
  BagReaderParams p = Params();
  p.imu_topic = "/imu/data";
  const Outcome o = ReadAll(path, p);
  EXPECT_EQ(o.code, IoErrorCode::kTopicMissing);
  EXPECT_EQ(o.messages, 0);
  EXPECT_NE(o.what.find("no topic /imu/data; its topics: "), std::string::npos) << o.what;
  EXPECT_NE(o.what.find("/livox/imu (sensor_msgs/Imu)"), std::string::npos) << o.what;
  p = Params();
  p.lidar_format = LidarFormat::kPointCloud2;
  EXPECT_EQ(ReadAll(path, p).code, IoErrorCode::kWrongType);
}

INSTANTIATE_TEST_SUITE_P(
    Bags, Ros2Formats,
    ::testing::Values(Format{"sqlite", BagFormat::kRos2Sqlite, BagCompression::kNone, 0},
                      Format{"mcap", BagFormat::kRos2Mcap, BagCompression::kNone, 0},
                      Format{"mcap_zstd", BagFormat::kRos2Mcap, BagCompression::kZstd, 0},
                      Format{"mcap_lz4", BagFormat::kRos2Mcap, BagCompression::kLz4, 0},
                      Format{"mcap_lz4_chunks", BagFormat::kRos2Mcap, BagCompression::kLz4, 8192}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Ros2Bag, ADb3FileAndTheFolderReadAlike) {
  const std::string dir = Write({"folder", BagFormat::kRos2Sqlite, BagCompression::kNone, 0});
  const std::string db3 = dir + "/" + fs::path(dir).filename().string() + "_0.db3";
  ASSERT_TRUE(fs::exists(dir + "/metadata.yaml"));
  ExpectSame(ReadMessages(db3, Params()), ReadMessages(dir, Params()));
  ExpectSame(ReadMessages(dir + "/metadata.yaml", Params()), ReadMessages(dir, Params()));
}

TEST(Ros2Bag, ABagCompressedByRosbag2IsRefusedByName) {
  const std::string dir = Write({"zstd", BagFormat::kRos2Sqlite, BagCompression::kNone, 0});
  std::ifstream in(dir + "/metadata.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string plain = "compression_format: \"\"";
  ASSERT_NE(text.find(plain), std::string::npos);
  text.replace(text.find(plain), plain.size(), "compression_format: zstd");
  std::ofstream(dir + "/metadata.yaml") << text;
  const Outcome o = ReadAll(dir, Params());
  EXPECT_EQ(o.code, IoErrorCode::kNotABag);
  EXPECT_NE(o.what.find("compressed by rosbag2 (zstd)"), std::string::npos) << o.what;
}

TEST(Ros2Bag, WriterRefusesCompressionsTheFormatLacks) {
  EXPECT_THROW(BagWriter(TempPath("x"), BagFormat::kRos2Sqlite, BagCompression::kZstd), IoError);
  EXPECT_THROW(BagWriter(TempPath("x.mcap"), BagFormat::kRos2Mcap, BagCompression::kBz2), IoError);
  EXPECT_THROW(BagWriter(TempPath("x.bag"), BagFormat::kRos1, BagCompression::kZstd), IoError);
  BagFormat f = BagFormat::kRos1;
  EXPECT_TRUE(ParseBagFormat("ros2-mcap", &f));
  EXPECT_EQ(f, BagFormat::kRos2Mcap);
  EXPECT_FALSE(ParseBagFormat("ros2", &f));
}

// ---- Damage ----------------------------------------------------------------------------

int TotalMessages() { return 200 + 50 + 10; }  // of Params(): IMU, poses, Livox scans

TEST(Ros2BagDamage, TruncatedMcapGivesCompleteMessagesThenTheError) {
  const std::string path = Write({"cut", BagFormat::kRos2Mcap, BagCompression::kZstd, 8192});
  const auto bytes = ReadBytes(path);
  int previous = -1;
  for (double fraction : {0.3, 0.6, 0.9, 0.999}) {
    const std::string cut = TempPath("cut.mcap");
    WriteBytes(cut, std::vector<char>(bytes.begin(), bytes.begin() + bytes.size() * fraction));
    const Outcome o = ReadAll(cut, Params());
    EXPECT_TRUE(o.threw) << fraction;
    EXPECT_EQ(o.code, IoErrorCode::kTruncated) << o.what;
    EXPECT_NE(o.what.find(cut), std::string::npos) << o.what;
    EXPECT_GE(o.messages, previous) << fraction;
    EXPECT_LT(o.messages, fraction < 0.99 ? TotalMessages() : TotalMessages() + 1);
    previous = o.messages;
  }
  EXPECT_GT(previous, TotalMessages() / 2);
}

TEST(Ros2BagDamage, TruncatedSqliteGivesCompleteMessagesThenTheError) {
  const std::string dir = Write({"cut", BagFormat::kRos2Sqlite, BagCompression::kNone, 0});
  const std::string db3 = dir + "/" + fs::path(dir).filename().string() + "_0.db3";
  const auto bytes = ReadBytes(db3);
  for (double fraction : {0.5, 0.9}) {
    WriteBytes(db3, std::vector<char>(bytes.begin(), bytes.begin() + bytes.size() * fraction));
    const Outcome o = ReadAll(dir, Params());
    EXPECT_TRUE(o.threw) << fraction;
    EXPECT_EQ(o.code, IoErrorCode::kTruncated) << o.what;
    EXPECT_NE(o.what.find("the file is cut"), std::string::npos) << o.what;
    EXPECT_LT(o.messages, TotalMessages());
    if (fraction > 0.8) {
      EXPECT_GT(o.messages, TotalMessages() / 2);
    }
  }
  WriteBytes(db3, {'n', 'o', 't', ' ', 's', 'q', 'l'});
  EXPECT_EQ(ReadAll(dir, Params()).code, IoErrorCode::kNotABag);
  const std::string junk = TempPath("junk.mcap");
  WriteBytes(junk, {'n', 'o', 't'});
  EXPECT_EQ(ReadAll(junk, Params()).code, IoErrorCode::kNotABag);
  EXPECT_EQ(ReadAll(TempPath("absent.db3"), Params()).code, IoErrorCode::kFileMissing);
}

// Each Chunk record of an MCAP: the byte offset of its record and of its compressed data.
std::vector<std::pair<size_t, size_t>> Chunks(const std::vector<char>& b) {
  std::vector<std::pair<size_t, size_t>> out;
  for (size_t pos = 8; pos + 9 <= b.size();) {
    std::uint64_t len = 0;
    std::memcpy(&len, b.data() + pos + 1, 8);
    if (b[pos] == 0x06) {
      std::uint32_t compression = 0;
      std::memcpy(&compression, b.data() + pos + 9 + 28, 4);
      out.emplace_back(pos, pos + 9 + 32 + compression + 8);
    }
    pos += 9 + len;
  }
  return out;
}

TEST(Ros2BagDamage, ACorruptChunkIsSkippedAndReported) {
  for (BagCompression c : {BagCompression::kZstd, BagCompression::kNone}) {
    const std::string path = Write({"corrupt", BagFormat::kRos2Mcap, c, 8192});
    auto bytes = ReadBytes(path);
    const auto chunks = Chunks(bytes);
    ASSERT_GT(chunks.size(), 4u);
    for (size_t k = 0; k < 16; ++k) bytes[chunks[2].second + 40 + k] ^= 0x5a;
    WriteBytes(path, bytes);
    BagReader reader(path, Params());
    BagMessage m;
    int n = 0;
    while (reader.Next(&m)) ++n;
    EXPECT_LT(n, TotalMessages());
    EXPECT_GT(n, TotalMessages() / 2);
    EXPECT_EQ(reader.stats().damage_skipped, 1u);
    ASSERT_FALSE(reader.warnings().empty());
    const std::string& w = reader.warnings().front();
    EXPECT_NE(w.find("at byte " + std::to_string(chunks[2].first)), std::string::npos) << w;
    // zstd may or may not notice; the CRC of the records always does.
    EXPECT_TRUE(w.find("does not decompress") != std::string::npos ||
                w.find("fails its CRC") != std::string::npos)
        << w;
  }
}

}  // namespace
}  // namespace ealio::io
