// Transforms: written latched, read back, chained between frames; damaged messages and
// bags give a clear error or the part before the damage.
#include "io/tf_message.h"

#include <gtest/gtest.h>

#include "io/bag_probe.h"
#include "io/bag_writer.h"
#include "io/io_error.h"
#include "io_test_util.h"

namespace ealio::io {
namespace {

using testing::MakeImu;
using testing::MakeScan;
using testing::TempPath;

constexpr double kT0 = 1600000000.0;

FrameTransform Edge(const std::string& parent, const std::string& child, double x, double yaw) {
  FrameTransform f;
  f.parent = parent;
  f.child = child;
  f.T_parent_child.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f.T_parent_child.translation() = Eigen::Vector3d(x, 1.0, -2.0);
  return f;
}

TEST(ChainTransforms, WalksEdgesEitherWayThroughSharedFrames) {
  const std::vector<FrameTransform> tf = {Edge("base", "imu", 0.5, 0.2),
                                          Edge("base", "mast", 1.0, -0.1),
                                          Edge("mast", "lidar", 0.3, 0.7)};
  const Eigen::Isometry3d want =
      tf[0].T_parent_child.inverse() * tf[1].T_parent_child * tf[2].T_parent_child;
  const auto got = ChainTransforms(tf, "imu", "lidar");
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(got->isApprox(want, 1e-12));
  EXPECT_TRUE(ChainTransforms(tf, "lidar", "imu")->isApprox(want.inverse(), 1e-12));
  EXPECT_TRUE(ChainTransforms(tf, "/imu", "imu")->isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_FALSE(ChainTransforms(tf, "imu", "camera").has_value());
  EXPECT_FALSE(ChainTransforms({}, "imu", "lidar").has_value());
}

TEST(TfMessage, WrittenLatchedAndReadBackByTheProbe) {
  const std::string path = TempPath("tf.bag");
  {
    BagWriter w(path, BagCompression::kNone);
    w.WriteTransforms(kTfStaticTopic, {Edge("base", "imu", 0.5, 0.2)}, kT0, true);
    for (int i = 0; i < 300; ++i) w.WriteImu("/imu", MakeImu(kT0 + 0.005 * i, i), "imu");
    w.WriteLivox("/livox/lidar", MakeScan(kT0, 20), "lidar");
    w.WriteTransforms(kTfTopic, {Edge("odom", "base", 2.0, 0.0)}, kT0 + 0.5, false);
  }
  const std::vector<char> bytes = testing::ReadBytes(path);
  EXPECT_NE(std::string(bytes.begin(), bytes.end()).find("latching=1"), std::string::npos);
  const BagProbe probe = ProbeBag(path);
  ASSERT_EQ(probe.tf_static.size(), 1u);
  EXPECT_EQ(probe.tf_static[0].child, "imu");
  EXPECT_TRUE(probe.tf_static[0].T_parent_child.isApprox(Edge("b", "i", 0.5, 0.2).T_parent_child));
  ASSERT_EQ(probe.tf.size(), 1u);
  EXPECT_EQ(probe.tf[0].parent, "odom");
  ASSERT_EQ(probe.topics.size(), 3u);  // /imu, /livox/lidar, /tf: /tf_static apart
  EXPECT_EQ(probe.topics[0].frame_id, "imu");
  EXPECT_NEAR(probe.topics[0].rate, 200.0, 1e-3);
  EXPECT_NEAR(probe.topics[0].acc_norm, MakeImu(kT0, 100).acc.norm(), 1e-9);  // the median of 201
  EXPECT_TRUE(probe.topics[1].lidar && probe.topics[1].livox_custom);
  EXPECT_EQ(probe.topics[1].frame_id, "lidar");
}

TEST(TfMessage, DamagedBytesAreACorruptMessage) {
  std::vector<std::uint8_t> empty;
  EXPECT_THROW(DecodeTfMessage(empty, "t"), IoError);
  std::vector<std::uint8_t> huge = {0xff, 0xff, 0xff, 0x0f, 0, 0, 0, 0};  // 268M transforms
  try {
    DecodeTfMessage(huge, "bag 'b' topic /tf");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kCorrupt);
    EXPECT_NE(std::string(e.what()).find("bag 'b' topic /tf"), std::string::npos);
  }
  const std::vector<std::uint8_t> cut = {1, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 50, 0, 0, 0};
  EXPECT_THROW(DecodeHeaderFrameId(cut, "m"), IoError);
}

TEST(BagProbe, ACutBagIsProbedUpToTheDamage) {
  const std::string path = TempPath("cut.bag");
  {
    BagWriter w(path, BagCompression::kNone, 4096);  // small chunks: most survive the cut
    for (int i = 0; i < 400; ++i) w.WriteImu("/imu", MakeImu(kT0 + 0.005 * i, i), "imu");
  }
  std::vector<char> bytes = testing::ReadBytes(path);
  bytes.resize(bytes.size() * 2 / 3);
  testing::WriteBytes(path, bytes);
  const BagProbe probe = ProbeBag(path);
  EXPECT_FALSE(probe.damage.empty());
  ASSERT_EQ(probe.topics.size(), 1u);
  EXPECT_GT(probe.topics[0].count, 100u);
  EXPECT_GT(probe.topics[0].acc_samples, 100u);
}

TEST(BagProbe, AMissingFileIsAnError) {
  try {
    ProbeBag(TempPath("missing.bag"));
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), IoErrorCode::kFileMissing);
  }
}

}  // namespace
}  // namespace ealio::io
