// Every kind of bad bag, made from a good one by truncation or byte edits: one IoError with
// its own code, never a crash, and every complete message before the damage.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "io/bag_reader.h"
#include "io/bag_writer.h"
#include "io/io_error.h"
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
constexpr int kImu = 400;

// 400 IMU samples and 20 scans in many small chunks (the default 768 kB threshold would
// put them all in one).
std::string GoodBag(BagCompression compression = BagCompression::kNone) {
  const std::string path = TempPath("good.bag");
  BagWriter w(path, compression);
  for (int i = 0; i < kImu; ++i) {
    w.WriteImu("/livox/imu", MakeImu(kT0 + 0.005 * i, i), "imu");
    if (i % 20 == 19) w.WriteLivox("/livox/lidar", MakeScan(kT0 + 0.005 * i, 3000), "livox");
  }
  return path;
}

TEST(BagDamage, MissingFileNotABagAndBadVersion) {
  Outcome o = ReadAll(TempPath("absent.bag"));
  EXPECT_EQ(o.code, IoErrorCode::kFileMissing);
  EXPECT_NE(o.what.find("absent.bag"), std::string::npos);
  const std::string text = TempPath("text.bag");
  WriteBytes(text, {'h', 'e', 'l', 'l', 'o', '\n'});
  EXPECT_EQ(ReadAll(text).code, IoErrorCode::kNotABag);
  auto bytes = ReadBytes(GoodBag());
  bytes[11] = '1';  // "#ROSBAG V2.1"
  const std::string v21 = TempPath("v21.bag");
  WriteBytes(v21, bytes);
  o = ReadAll(v21);
  EXPECT_EQ(o.code, IoErrorCode::kBadVersion);
  EXPECT_NE(o.what.find("2.1"), std::string::npos) << o.what;
}

TEST(BagDamage, TruncationYieldsCompleteMessagesThenTheError) {
  const auto bytes = ReadBytes(GoodBag());
  const int total = ReadAll(GoodBag()).messages;
  ASSERT_EQ(total, kImu + 20);
  int previous = -1;
  for (double fraction : {0.0001, 0.3, 0.5, 0.77, 0.95, 0.999}) {
    auto cut = bytes;
    cut.resize(static_cast<size_t>(fraction * bytes.size()));
    const std::string path = TempPath("cut.bag");
    WriteBytes(path, cut);
    const Outcome o = ReadAll(path);
    EXPECT_TRUE(o.threw) << fraction;
    EXPECT_EQ(o.code, IoErrorCode::kTruncated) << fraction << ": " << o.what;
    EXPECT_NE(o.what.find("cut.bag"), std::string::npos);
    EXPECT_GE(o.messages, previous) << "a longer prefix never yields fewer messages";
    EXPECT_LE(o.messages, total);
    previous = o.messages;
  }
  EXPECT_GT(previous, total / 2);
}

// A damaged chunk costs the messages it holds, not the rest of the bag: they are skipped
// with a warning naming the file, and every other message is read.
TEST(BagDamage, CorruptChunkBytesSkipThatChunk) {
  const int total = ReadAll(GoodBag()).messages;
  for (BagCompression c : {BagCompression::kNone, BagCompression::kLz4, BagCompression::kBz2}) {
    auto bytes = ReadBytes(GoodBag(c));
    if (c == BagCompression::kNone) {
      // The bag format has no checksums: damaged payload values of an uncompressed chunk are
      // undetectable, so damage a record header inside the chunk (a message's op byte).
      const std::string op = std::string("op=") + '\x02';
      auto it = std::search(bytes.begin() + 4200, bytes.end(), op.begin(), op.end());
      ASSERT_NE(it, bytes.end());
      *(it + 3) = '\x09';
    } else {
      // The first chunk record follows the 4096-byte bag header record; damage its payload.
      for (size_t i = 5000; i < 5400; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
    }
    const std::string path = TempPath("corrupt.bag");
    WriteBytes(path, bytes);
    const BagReaderParams params;
    BagReader reader(path, params);
    BagMessage msg;
    int n = 0;
    while (reader.Next(&msg)) ++n;
    EXPECT_LT(n, total) << static_cast<int>(c);
    EXPECT_GT(n, total / 4) << static_cast<int>(c) << ": the chunks after the damage are read";
    if (c == BagCompression::kNone) {
      EXPECT_EQ(n, total - 1) << "one record, one message";
    }
    EXPECT_GE(reader.stats().damage_skipped, 1u);
    ASSERT_FALSE(reader.warnings().empty());
    EXPECT_NE(reader.warnings()[0].find("corrupt.bag"), std::string::npos);
    EXPECT_NE(reader.warnings()[0].find("skipped"), std::string::npos) << reader.warnings()[0];
  }
}

// A bag of nothing but its magic, and a path that is not a file, say what they are rather
// than name a missing topic or "not a ROS bag".
TEST(BagDamage, AnEmptyBagOrADirectorySayWhatTheyAre) {
  const std::string magic = TempPath("magic.bag");
  WriteBytes(magic, {'#', 'R', 'O', 'S', 'B', 'A', 'G', ' ', 'V', '2', '.', '0', '\n'});
  const Outcome empty = ReadAll(magic);
  EXPECT_EQ(empty.code, IoErrorCode::kTopicMissing);
  EXPECT_NE(empty.what.find("holds no topics at all"), std::string::npos) << empty.what;
  const std::string dir = TempPath("dir.bag");
  std::filesystem::create_directories(dir);
  const Outcome directory = ReadAll(dir);
  EXPECT_NE(directory.what.find("not a regular file"), std::string::npos) << directory.what;
  std::filesystem::remove(dir);
}

// A bag closed without a message (as rosbag and BagWriter write one: a header whose index
// starts at the end of the file) is complete and empty, not truncated.
TEST(BagDamage, AValidEmptyBagHoldsNoTopicsAndIsNotTruncated) {
  const std::string path = TempPath("closed_empty.bag");
  { BagWriter w(path); }
  const Outcome empty = ReadAll(path);
  EXPECT_EQ(empty.code, IoErrorCode::kTopicMissing) << empty.what;
  EXPECT_NE(empty.what.find("holds no topics at all"), std::string::npos) << empty.what;
  EXPECT_EQ(empty.what.find("before the end of its index"), std::string::npos) << empty.what;
}

TEST(BagDamage, TopicMissingListsTheBagsTopics) {
  BagReaderParams params;
  params.gt_topic = "/gt_poses";
  const Outcome o = ReadAll(GoodBag(), params);
  EXPECT_EQ(o.code, IoErrorCode::kTopicMissing);
  EXPECT_NE(o.what.find("/gt_poses"), std::string::npos);
  EXPECT_NE(o.what.find("/livox/imu (sensor_msgs/Imu)"), std::string::npos) << o.what;
}

TEST(BagDamage, WrongType) {
  BagReaderParams params;
  params.lidar_format = LidarFormat::kPointCloud2;
  const Outcome o = ReadAll(GoodBag(), params);
  EXPECT_EQ(o.code, IoErrorCode::kWrongType);
  EXPECT_NE(o.what.find("livox_ros_driver/CustomMsg"), std::string::npos) << o.what;
}

// A message that does not decode (here a point_num that disagrees with its points) is
// skipped with a warning naming its topic and time; the messages after it are read.
TEST(BagDamage, PointNumDisagreeingWithPointsSkipsThatMessage) {
  const std::string path = TempPath("pn.bag");
  {
    BagWriter w(path);
    w.WriteImu("/livox/imu", MakeImu(kT0, 0), "imu");
    LivoxCloud cloud;
    cloud.stamp = kT0 + 0.01;
    cloud.timebase = static_cast<std::uint64_t>(cloud.stamp * 1e9);
    cloud.points.resize(5);
    cloud.point_num = 6;
    w.WriteLivoxCloud("/livox/lidar", cloud);
    w.WriteLivox("/livox/lidar", MakeScan(kT0 + 0.1, 10), "livox");
  }
  const BagReaderParams params;
  BagReader reader(path, params);
  BagMessage msg;
  int scans = 0, imu = 0;
  while (reader.Next(&msg)) {
    scans += msg.kind == BagMessageKind::kLidar;
    imu += msg.kind == BagMessageKind::kImu;
  }
  EXPECT_EQ(imu, 1);
  EXPECT_EQ(scans, 1);
  EXPECT_EQ(reader.stats().messages_skipped, 1u);
  ASSERT_EQ(reader.warnings().size(), 1u);
  const std::string& w = reader.warnings()[0];
  EXPECT_NE(w.find("point_num 6"), std::string::npos) << w;
  EXPECT_NE(w.find("topic /livox/lidar at t=1600000000.01"), std::string::npos) << w;
}

// Every message of a topic failing to decode is not damage but a wrong layout: the reader
// stops with the error rather than skip the whole topic.
TEST(BagDamage, ATopicThatNeverDecodesIsAnError) {
  const std::string path = TempPath("pn_all.bag");
  {
    BagWriter w(path);
    for (int i = 0; i < 30; ++i) {
      LivoxCloud cloud;
      cloud.stamp = kT0 + 0.1 * i;
      cloud.timebase = static_cast<std::uint64_t>(cloud.stamp * 1e9);
      cloud.points.resize(5);
      cloud.point_num = 6;
      w.WriteLivoxCloud("/livox/lidar", cloud);
    }
  }
  BagReaderParams params;
  params.imu_topic.clear();
  const Outcome o = ReadAll(path, params);
  EXPECT_TRUE(o.threw);
  EXPECT_EQ(o.code, IoErrorCode::kBadMessage);
  EXPECT_NE(o.what.find("in a row"), std::string::npos) << o.what;
}

TEST(BagDamage, NonFinitePointsAreDroppedAndCounted) {
  const std::string path = TempPath("nan.bag");
  {
    BagWriter w(path);
    w.WriteImu("/livox/imu", MakeImu(kT0, 0), "imu");
    LidarScan scan = MakeScan(kT0, 10);
    scan.points[2].p_lidar.x() = std::numeric_limits<float>::quiet_NaN();
    scan.points[7].p_lidar.z() = std::numeric_limits<float>::infinity();
    w.WriteLivox("/livox/lidar", scan, "livox");
    w.WritePointCloud2("/points", scan, "lidar");
  }
  for (LidarFormat format : {LidarFormat::kLivoxCustom, LidarFormat::kPointCloud2}) {
    BagReaderParams params;
    params.lidar_format = format;
    if (format == LidarFormat::kPointCloud2) params.lidar_topic = "/points";
    BagReader reader(path, params);
    BagMessage msg;
    std::size_t points = 0;
    while (reader.Next(&msg)) {
      if (msg.kind == BagMessageKind::kLidar) points = msg.scan.points.size();
    }
    EXPECT_EQ(points, 8u);
    EXPECT_EQ(reader.stats().points_dropped_nonfinite, 2u);
  }
}

TEST(BagDamage, UnclosedBagIsReadSequentially) {
  // A bag whose writer never wrote the index: the header's index_pos is 0.
  auto bytes = ReadBytes(GoodBag());
  const std::string key = "index_pos=";
  const auto it = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  ASSERT_NE(it, bytes.end());
  std::uint64_t index_pos = 0;
  std::memcpy(&index_pos, &*(it + key.size()), 8);
  std::memset(&*(it + key.size()), 0, 8);
  bytes.resize(index_pos);  // drop the index too
  const std::string path = TempPath("unclosed.bag");
  WriteBytes(path, bytes);
  const BagReaderParams params;
  BagReader reader(path, params);
  BagMessage msg;
  int n = 0;
  while (reader.Next(&msg)) ++n;
  EXPECT_EQ(n, kImu + 20);
  EXPECT_FALSE(reader.stats().indexed);
  EXPECT_EQ(reader.warnings().size(), 1u);
}

}  // namespace
}  // namespace ealio::io
