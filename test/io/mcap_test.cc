// MCAP files built here record by record from the MCAP specification (magic, Header,
// Schema, Channel, Message and Chunk records, DataEnd, Footer), to test what BagWriter never
// writes: an lz4 chunk out of time order, undefined channels and schemas, short messages.
#include <lz4frame.h>
#include <zlib.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/bag_info.h"
#include "io/bag_reader.h"
#include "io/io_error.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

using testing::Outcome;
using testing::ReadAll;
using testing::TempPath;

using Bytes = std::vector<std::uint8_t>;

template <typename T>
void Put(Bytes& b, T v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  b.insert(b.end(), p, p + sizeof(T));
}
void PutStr(Bytes& b, const std::string& s) {
  Put(b, static_cast<std::uint32_t>(s.size()));
  b.insert(b.end(), s.begin(), s.end());
}
Bytes Rec(std::uint8_t op, const Bytes& content) {
  Bytes r{op};
  Put(r, static_cast<std::uint64_t>(content.size()));
  r.insert(r.end(), content.begin(), content.end());
  return r;
}
Bytes Schema(std::uint16_t id, const std::string& name) {
  Bytes c;
  Put(c, id);
  PutStr(c, name);
  PutStr(c, "ros2msg");
  PutStr(c, "");  // definition: not read
  return Rec(0x03, c);
}
Bytes Channel(std::uint16_t id, std::uint16_t schema, const std::string& topic) {
  Bytes c;
  Put(c, id);
  Put(c, schema);
  PutStr(c, topic);
  PutStr(c, "cdr");
  Put(c, std::uint32_t{0});  // metadata
  return Rec(0x04, c);
}
Bytes Message(std::uint16_t channel, std::uint64_t t, const Bytes& data) {
  Bytes c;
  Put(c, channel);
  Put(c, std::uint32_t{0});
  Put(c, t);
  Put(c, t);
  c.insert(c.end(), data.begin(), data.end());
  return Rec(0x05, c);
}

// sensor_msgs/msg/Imu in CDR: "imu\0" ends the header at byte 16, so the 37 float64 need no
// padding.
Bytes ImuCdr(std::uint64_t t_ns) {
  Bytes b{0x00, 0x01, 0x00, 0x00};
  Put(b, static_cast<std::int32_t>(t_ns / 1000000000));
  Put(b, static_cast<std::uint32_t>(t_ns % 1000000000));
  PutStr(b, std::string("imu\0", 4));
  for (int i = 0; i < 37; ++i) Put(b, i == 3 ? 1.0 : 0.001 * i);
  return b;
}

Bytes Lz4Chunk(const Bytes& records, std::uint64_t first, std::uint64_t last) {
  Bytes compressed(LZ4F_compressFrameBound(records.size(), nullptr));
  compressed.resize(LZ4F_compressFrame(compressed.data(), compressed.size(), records.data(),
                                       records.size(), nullptr));
  Bytes c;
  Put(c, first);
  Put(c, last);
  Put(c, static_cast<std::uint64_t>(records.size()));
  Put(c, static_cast<std::uint32_t>(crc32(0, records.data(), records.size())));
  PutStr(c, "lz4");
  Put(c, static_cast<std::uint64_t>(compressed.size()));
  c.insert(c.end(), compressed.begin(), compressed.end());
  return Rec(0x06, c);
}

const std::uint64_t kT = 1666000000000000000ull;

// magic, Header, `body`, DataEnd, [Footer with no summary, magic].
std::string WriteMcap(const std::string& name, const Bytes& body, bool footer = true) {
  const std::string magic = "\x89MCAP0\r\n";
  Bytes b(magic.begin(), magic.end());
  Bytes header;
  PutStr(header, "ros2");
  PutStr(header, "test");
  for (const Bytes& r : {Rec(0x01, header), body, Rec(0x0F, Bytes(4, 0))}) {
    b.insert(b.end(), r.begin(), r.end());
  }
  if (footer) {
    const Bytes f = Rec(0x02, Bytes(20, 0));
    b.insert(b.end(), f.begin(), f.end());
    b.insert(b.end(), magic.begin(), magic.end());
  }
  const std::string path = TempPath(name);
  testing::WriteBytes(path, std::vector<char>(b.begin(), b.end()));
  return path;
}

Bytes Cat(const std::vector<Bytes>& parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

BagReaderParams ImuOnly() {
  BagReaderParams p;
  p.lidar_topic.clear();
  return p;
}

TEST(Mcap, AnLz4ChunkIsReadInLogTimeOrder) {
  const Bytes records =
      Cat({Schema(1, "sensor_msgs/msg/Imu"), Channel(3, 1, "/livox/imu"),
           Message(3, kT + 30, ImuCdr(kT + 30)), Message(3, kT + 10, ImuCdr(kT + 10)),
           Message(3, kT + 20, ImuCdr(kT + 20))});
  const std::string path = WriteMcap("lz4.mcap", Lz4Chunk(records, kT + 10, kT + 30));
  BagReader reader(path, ImuOnly());
  std::vector<double> times;
  BagMessage m;
  while (reader.Next(&m)) {
    times.push_back(m.stamp);
    EXPECT_EQ(m.imu.gyro, Eigen::Vector3d(0.001 * 13, 0.001 * 14, 0.001 * 15));
    EXPECT_EQ(m.imu.acc, Eigen::Vector3d(0.001 * 25, 0.001 * 26, 0.001 * 27));
  }
  EXPECT_EQ(times, (std::vector<double>{(kT + 10) * 1e-9, (kT + 20) * 1e-9, (kT + 30) * 1e-9}));
  EXPECT_FALSE(reader.stats().indexed);  // no summary: the channels come as they are met
}

TEST(Mcap, AMessageOfAnUndefinedChannel) {
  const std::string path = WriteMcap(
      "channel.mcap", Cat({Schema(1, "sensor_msgs/msg/Imu"), Channel(1, 1, "/livox/imu"),
                           Message(1, kT, ImuCdr(kT)), Message(7, kT + 5, ImuCdr(kT + 5))}));
  const Outcome o = ReadAll(path, ImuOnly());
  EXPECT_EQ(o.messages, 1);
  EXPECT_EQ(o.code, IoErrorCode::kCorrupt);
  EXPECT_NE(o.what.find("message of channel 7, which the file has not defined"), std::string::npos)
      << o.what;
}

TEST(Mcap, AChannelOfAnUndefinedSchema) {
  const Bytes records = Cat({Schema(1, "sensor_msgs/msg/Imu"), Channel(1, 1, "/livox/imu"),
                             Message(1, kT, ImuCdr(kT)), Channel(2, 9, "/imu/data")});
  const Outcome o = ReadAll(WriteMcap("schema.mcap", Lz4Chunk(records, kT, kT)), ImuOnly());
  EXPECT_EQ(o.messages, 1);
  EXPECT_EQ(o.code, IoErrorCode::kCorrupt);
  EXPECT_NE(o.what.find("refers to schema 9, which the file has not defined"), std::string::npos)
      << o.what;
}

TEST(Mcap, AFileWithoutItsFooterIsTruncated) {
  const std::string path = WriteMcap("nofooter.mcap",
                                     Cat({Schema(1, "sensor_msgs/msg/Imu"),
                                          Channel(1, 1, "/livox/imu"), Message(1, kT, ImuCdr(kT))}),
                                     false);
  const Outcome o = ReadAll(path, ImuOnly());
  EXPECT_EQ(o.messages, 1);
  EXPECT_EQ(o.code, IoErrorCode::kTruncated);
  EXPECT_NE(o.what.find("before its footer"), std::string::npos) << o.what;
}

// A CDR message shorter than its fields costs that message, as an undecodable ROS1 message
// does: a warning naming it and the cause; twenty in a row stop the reader.
TEST(Mcap, AShortCdrMessageIsSkippedWithItsCause) {
  Bytes cut = ImuCdr(kT + 5);
  cut.resize(40);
  std::vector<Bytes> parts = {Schema(1, "sensor_msgs/msg/Imu"), Channel(1, 1, "/livox/imu"),
                              Message(1, kT, ImuCdr(kT)), Message(1, kT + 5, cut),
                              Message(1, kT + 9, ImuCdr(kT + 9))};
  const std::string path = WriteMcap("short.mcap", Cat(parts));
  BagReader reader(path, ImuOnly());
  BagMessage m;
  int n = 0;
  while (reader.Next(&m)) ++n;
  EXPECT_EQ(n, 2);
  EXPECT_EQ(reader.stats().messages_skipped, 1u);
  bool named = false;
  for (const std::string& w : reader.warnings()) {
    named = named || (w.find("topic /livox/imu at t=") != std::string::npos &&
                      w.find("is shorter than its fields: it ends in field") != std::string::npos);
  }
  EXPECT_TRUE(named);

  for (int i = 0; i < 25; ++i) parts.push_back(Message(1, kT + 10 + i, cut));
  const Outcome o = ReadAll(WriteMcap("shorts.mcap", Cat(parts)), ImuOnly());
  EXPECT_EQ(o.messages, 2);
  EXPECT_EQ(o.code, IoErrorCode::kCorrupt);
  EXPECT_NE(o.what.find("in a row do not decode"), std::string::npos) << o.what;
}

// A type ealio does not read (tf2) is listed, and never decoded.
TEST(Mcap, OtherTypesPassThroughUndecoded) {
  const std::string path = WriteMcap(
      "tf.mcap", Cat({Schema(1, "sensor_msgs/msg/Imu"), Schema(2, "tf2_msgs/msg/TFMessage"),
                      Channel(1, 1, "/livox/imu"), Channel(2, 2, "/tf"),
                      Message(2, kT, Bytes{0, 1, 0, 0, 9}), Message(1, kT, ImuCdr(kT))}));
  EXPECT_EQ(ReadAll(path, ImuOnly()).messages, 1);
  const BagInfo info = ReadBagInfo(path);
  ASSERT_EQ(info.topics.size(), 2u);
  EXPECT_EQ(info.topics[1].topic, "/tf");
  EXPECT_EQ(info.topics[1].type, "tf2_msgs/msg/TFMessage");
  BagReaderParams tf = ImuOnly();
  tf.imu_topic = "/tf";
  const Outcome o = ReadAll(path, tf);
  EXPECT_EQ(o.code, IoErrorCode::kWrongType);
  EXPECT_NE(o.what.find("tf2_msgs/msg/TFMessage"), std::string::npos) << o.what;
}

}  // namespace
}  // namespace ealio::io
