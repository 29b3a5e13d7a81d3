// CDR to ROS1 conversion of each message type, against byte arrays built here by the rules
// of OMG CDR (XCDR1, little-endian): a 4-byte encapsulation header {0, 1, 0, 0}; every
// primitive aligned to its size counted from the end of that header; strings as a uint32
// length that counts the NUL, then the characters and the NUL.
#include "io/cdr.h"

#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/io_error.h"
#include "io/message_decode.h"

namespace ealio::io {
namespace {

// Builds a CDR message field by field, padding as the spec says.
class Cdr {
 public:
  Cdr() : b_{0x00, 0x01, 0x00, 0x00} {}
  template <typename T>
  Cdr& Put(T v) {
    while ((b_.size() - 4) % sizeof(T) != 0) b_.push_back(0);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b_.insert(b_.end(), p, p + sizeof(T));
    return *this;
  }
  Cdr& Str(const std::string& s) {
    Put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
    return *this;
  }
  Cdr& Header(std::int32_t sec, std::uint32_t nsec, const std::string& frame) {
    return Put(sec).Put(nsec).Str(frame);
  }
  size_t offset() const { return b_.size() - 4; }  // of the next byte, from the data's start
  std::vector<std::uint8_t>& bytes() { return b_; }

 private:
  std::vector<std::uint8_t> b_;
};

std::vector<std::uint8_t> ToRos1(MessageType type, const std::vector<std::uint8_t>& cdr) {
  return CdrToRos1(type, cdr.data(), cdr.size());
}

// Every prefix of a message throws kCorrupt (no crash, no partial message), and converting
// back gives the very bytes the spec's rules built.
void ExpectStrictAndReversible(MessageType type, const std::vector<std::uint8_t>& cdr) {
  for (size_t n = 0; n < cdr.size(); ++n) {
    try {
      CdrToRos1(type, cdr.data(), n);
      ADD_FAILURE() << "a prefix of " << n << " of " << cdr.size() << " bytes converted";
    } catch (const IoError& e) {
      EXPECT_EQ(e.code(), IoErrorCode::kCorrupt);
    }
  }
  const std::vector<std::uint8_t> ros1 = ToRos1(type, cdr);
  EXPECT_EQ(Ros1ToCdr(type, ros1.data(), ros1.size()), cdr);
}

Cdr ImuCdr(const std::string& frame) {
  Cdr c;
  c.Header(1666000000, 250000000, frame);
  for (double q : {0.0, 0.0, 0.0, 1.0}) c.Put(q);
  for (int i = 0; i < 9; ++i) c.Put(i == 0 ? -1.0 : 0.0);
  for (double w : {0.01, -0.02, 0.03}) c.Put(w);
  for (int i = 0; i < 9; ++i) c.Put(0.0);
  for (double a : {0.1, 0.2, 1.0}) c.Put(a);
  for (int i = 0; i < 9; ++i) c.Put(0.0);
  return c;
}

// The frame_id's length moves the first float64 onto each alignment case: "imu" ends the
// string at byte 16 (no padding), "ab" at 15 (1 byte), "abcd" at 17 (7 bytes).
TEST(Cdr, ImuAtEachAlignmentOfTheFirstDouble) {
  for (const std::string frame : {"imu", "ab", "abcd", ""}) {
    Cdr c = ImuCdr(frame);
    const size_t string_end = 8 + 4 + frame.size() + 1;
    EXPECT_EQ(c.bytes().size() - 4,
              (string_end + 7) / 8 * 8 + 8 * (4 + 9 + 3 + 9 + 3 + 9));  // 37 float64
    std::vector<std::uint8_t> ros1 = ToRos1(MessageType::kImu, c.bytes());
    // ROS1: seq, sec, nsec, string without NUL, then the 37 float64 packed.
    EXPECT_EQ(ros1.size(), 4 + 8 + 4 + frame.size() + 37 * 8);
    const ImuSample s = DecodeImu(ros1, 1.0, "imu");
    EXPECT_DOUBLE_EQ(s.time, 1666000000.25);
    EXPECT_EQ(s.gyro, Eigen::Vector3d(0.01, -0.02, 0.03));
    EXPECT_EQ(s.acc, Eigen::Vector3d(0.1, 0.2, 1.0));
    ExpectStrictAndReversible(MessageType::kImu, c.bytes());
  }
}

TEST(Cdr, PoseStamped) {
  Cdr c;
  c.Header(1666000001, 5, "world");
  for (double v : {1.5, -2.0, 3.25, 0.0, 0.0, 0.0, 1.0}) c.Put(v);
  EXPECT_EQ(c.bytes().size(), 4u + 24 + 7 * 8);  // "world\0" ends at 18, padded to 24
  std::vector<std::uint8_t> ros1 = ToRos1(MessageType::kPoseStamped, c.bytes());
  const StampedPose p = DecodePose(ros1, "pose");
  EXPECT_DOUBLE_EQ(p.time, 1666000001.000000005);
  EXPECT_EQ(p.p, Eigen::Vector3d(1.5, -2.0, 3.25));
  EXPECT_DOUBLE_EQ(p.q.w(), 1.0);
  ExpectStrictAndReversible(MessageType::kPoseStamped, c.bytes());
}

// PointField packs a uint8 between uint32s (3 bytes of padding after datatype), and the
// bools before point_step and after data are unaligned bytes.
TEST(Cdr, PointCloud2WithPaddedFields) {
  Cdr c;
  c.Header(1666000002, 0, "velodyne");
  c.Put<std::uint32_t>(1).Put<std::uint32_t>(2);  // height, width
  c.Put<std::uint32_t>(2);                        // fields
  c.Str("x").Put<std::uint32_t>(0).Put<std::uint8_t>(7);
  const size_t after_datatype = c.offset();
  c.Put<std::uint32_t>(1);
  c.Str("time").Put<std::uint32_t>(4).Put<std::uint8_t>(7).Put<std::uint32_t>(1);
  c.Put<std::uint8_t>(0);                          // is_bigendian
  c.Put<std::uint32_t>(8).Put<std::uint32_t>(16);  // point_step, row_step
  c.Put<std::uint32_t>(16);
  for (float v : {1.0f, 0.0f, 2.0f, 0.05f}) {
    for (int k = 0; k < 4; ++k) c.Put(reinterpret_cast<const std::uint8_t*>(&v)[k]);
  }
  c.Put<std::uint8_t>(1);             // is_dense
  EXPECT_EQ(after_datatype % 4, 1u);  // 3 bytes of padding before count
  std::vector<std::uint8_t> ros1 = ToRos1(MessageType::kPointCloud2, c.bytes());
  const RawCloud cloud = DecodePointCloud2(ros1, "cloud");
  EXPECT_EQ(cloud.frame_id, "velodyne");
  ASSERT_EQ(cloud.fields.size(), 2u);
  EXPECT_EQ(cloud.fields[1].name, "time");
  EXPECT_EQ(cloud.fields[1].offset, 4u);
  EXPECT_EQ(cloud.fields[1].type, FieldType::kFloat32);
  EXPECT_EQ(cloud.point_step, 8u);
  EXPECT_EQ(cloud.row_step, 16u);
  ASSERT_EQ(cloud.data.size(), 16u);
  float t = 0.0f;
  std::memcpy(&t, cloud.data.data() + 12, 4);
  EXPECT_EQ(t, 0.05f);
  EXPECT_TRUE(cloud.is_dense);
  ExpectStrictAndReversible(MessageType::kPointCloud2, c.bytes());
}

// A CustomPoint is 19 bytes of fields; the next point's uint32 starts 1 padding byte later.
// timebase is a uint64 aligned to 8 after the header.
TEST(Cdr, LivoxCustomMsgPointsArePadded) {
  Cdr c;
  c.Header(1666000003, 100, "livox_frame");  // "livox_frame\0" ends at 24: aligned
  c.Put<std::uint64_t>(1666000003000000100ull).Put<std::uint32_t>(2);
  c.Put<std::uint8_t>(1).Put<std::uint8_t>(0).Put<std::uint8_t>(0).Put<std::uint8_t>(0);
  c.Put<std::uint32_t>(2);
  const size_t first = c.offset();
  c.Put<std::uint32_t>(0).Put(1.0f).Put(2.0f).Put(3.0f);
  c.Put<std::uint8_t>(10).Put<std::uint8_t>(0x10).Put<std::uint8_t>(1);
  c.Put<std::uint32_t>(100000).Put(-1.0f).Put(-2.0f).Put(-3.0f);
  c.Put<std::uint8_t>(20).Put<std::uint8_t>(0).Put<std::uint8_t>(5);
  EXPECT_EQ(c.offset() - first, 20u + 19u);
  std::vector<std::uint8_t> ros1 = ToRos1(MessageType::kLivoxCustom, c.bytes());
  const LivoxCloud cloud = DecodeLivox(ros1, "livox");
  EXPECT_EQ(cloud.timebase, 1666000003000000100ull);
  EXPECT_EQ(cloud.lidar_id, 1);
  ASSERT_EQ(cloud.points.size(), 2u);
  EXPECT_EQ(cloud.points[1].offset_time, 100000u);
  EXPECT_EQ(cloud.points[1].z, -3.0f);
  EXPECT_EQ(cloud.points[1].reflectivity, 20);
  EXPECT_EQ(cloud.points[1].line, 5);
  EXPECT_EQ(cloud.points[0].tag, 0x10);
  ExpectStrictAndReversible(MessageType::kLivoxCustom, c.bytes());
}

TEST(Cdr, RefusesWhatItCannotConvert) {
  auto code_of = [](const std::vector<std::uint8_t>& b, const std::string& text) {
    try {
      ToRos1(MessageType::kPoseStamped, b);
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
      return e.code();
    }
    ADD_FAILURE() << "converted";
    return IoErrorCode::kWriteFailed;
  };
  Cdr big_endian;
  big_endian.Header(1, 0, "w");
  big_endian.bytes()[1] = 0x00;
  EXPECT_EQ(code_of(big_endian.bytes(), "encapsulation"), IoErrorCode::kCorrupt);
  Cdr negative;
  negative.Header(-5, 0, "w");
  for (int i = 0; i < 7; ++i) negative.Put(0.0);
  EXPECT_EQ(code_of(negative.bytes(), "negative time"), IoErrorCode::kCorrupt);
  Cdr no_nul;
  no_nul.Header(1, 0, "w");
  for (int i = 0; i < 7; ++i) no_nul.Put(0.0);
  no_nul.bytes()[4 + 12 + 1] = 'x';  // the NUL after "w"
  EXPECT_EQ(code_of(no_nul.bytes(), "lacks its NUL"), IoErrorCode::kCorrupt);
  EXPECT_EQ(code_of({0x00, 0x01}, "encapsulation header"), IoErrorCode::kCorrupt);

  // A ROS1 time past ROS2's int32 seconds is refused, not wrapped.
  std::vector<std::uint8_t> ros1(4 + 8 + 4 + 56, 0);
  const std::uint32_t sec = 3000000000u;
  std::memcpy(ros1.data() + 4, &sec, 4);
  try {
    Ros1ToCdr(MessageType::kPoseStamped, ros1.data(), ros1.size());
    ADD_FAILURE() << "converted";
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kBadMessage);
  }
}

TEST(Cdr, TypeNamesAndDefinitions) {
  MessageType t = MessageType::kOdometry;
  ASSERT_TRUE(FromRos2TypeName("sensor_msgs/msg/Imu", &t));
  EXPECT_EQ(t, MessageType::kImu);
  ASSERT_TRUE(FromRos2TypeName("livox_ros_driver/msg/CustomMsg", &t));
  EXPECT_EQ(t, MessageType::kLivoxCustom);
  EXPECT_FALSE(FromRos2TypeName("tf2_msgs/msg/TFMessage", &t));
  EXPECT_STREQ(Ros2TypeName(MessageType::kLivoxCustom), "livox_ros_driver2/msg/CustomMsg");

  const std::string imu = Ros2MessageDefinition(MessageType::kImu);
  EXPECT_EQ(imu.rfind("std_msgs/Header header\ngeometry_msgs/Quaternion orientation\n", 0), 0u)
      << imu;
  EXPECT_NE(imu.find("float64[9] orientation_covariance\n"), std::string::npos);
  EXPECT_NE(imu.find("\n" + std::string(80, '=') + "\nMSG: std_msgs/Header\n"), std::string::npos);
  EXPECT_NE(imu.find("MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"),
            std::string::npos);
  EXPECT_EQ(imu.find("seq"), std::string::npos);  // ROS2's Header has none
  const std::string livox = Ros2MessageDefinition(MessageType::kLivoxCustom);
  EXPECT_NE(livox.find("livox_ros_driver2/CustomPoint[] points\n"), std::string::npos);
  EXPECT_NE(livox.find("uint8[3] rsvd\n"), std::string::npos);
}

}  // namespace
}  // namespace ealio::io
