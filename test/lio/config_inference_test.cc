// Configurations inferred from small bags: topics, LiDAR kind, accelerometer unit and the
// extrinsic, each from what the bag says; the refusals; and config_used.yaml read back.
#include "lio/config_inference.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "lio/config_writer.h"
#include "sensor_bag.h"

namespace ealio::lio {
namespace {

using testing::ImuStream;
using testing::LidarStream;
using testing::SensorBag;
using testing::Transform;

std::string TempBag(const std::string& name) {
  const std::string dir = std::string(EALIO_BINARY_DIR) + "/test_lio_tmp";
  std::filesystem::create_directories(dir);
  return dir + "/config_inference_" + name + "_" + std::to_string(::getpid()) + ".bag";
}

ResolvedConfig Resolve(const SensorBag& spec, const std::string& name,
                       InferenceRequest request = {}) {
  request.bag = TempBag(name);
  testing::WriteSensorBag(request.bag, spec);
  request.config_dir = std::string(EALIO_SOURCE_DIR) + "/config";
  ResolvedConfig r = ResolveConfig(request);
  std::filesystem::remove(request.bag);
  return r;
}

std::string ErrorOf(const SensorBag& spec, const std::string& name, InferenceRequest request = {}) {
  try {
    Resolve(spec, name, request);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool Inferred(const ResolvedConfig& r, const std::string& key) {
  return std::any_of(r.inferred.begin(), r.inferred.end(),
                     [&](const InferredKey& k) { return k.key == key; });
}

// A Livox Avia and its built-in IMU in g, with the extrinsic on /tf_static.
SensorBag AviaBag() {
  SensorBag b;
  b.imus = {ImuStream{"/livox/imu", 200.0, true, "imu"}};
  b.tf_static = {Transform("imu", "lidar", Eigen::Vector3d(0.1, -0.2, 0.3), 0.5)};
  return b;
}

TEST(ConfigInference, ABagWithoutAConfigGivesEverySensorKey) {
  const ResolvedConfig r = Resolve(AviaBag(), "avia");
  EXPECT_EQ(r.config.input.lidar_topic, "/livox/lidar");
  EXPECT_EQ(r.config.input.lidar_format, io::LidarFormat::kLivoxCustom);
  EXPECT_EQ(r.config.input.imu_topic, "/livox/imu");
  EXPECT_EQ(r.config.input.imu_acc_scale, io::kStandardGravity);
  EXPECT_TRUE(
      r.config.odometry.T_imu_lidar.translation().isApprox(Eigen::Vector3d(0.1, -0.2, 0.3)));
  EXPECT_NEAR(Eigen::AngleAxisd(r.config.odometry.T_imu_lidar.linear()).angle(), 0.5, 1e-12);
  for (const std::string& key : InferableKeys()) EXPECT_TRUE(Inferred(r, key)) << key;
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_EQ(r.config.name, "avia");  // every other key from config/avia.yaml
  EXPECT_DOUBLE_EQ(r.config.odometry.preprocess.min_range, 1.0);
}

TEST(ConfigInference, TwoImuTopicsGiveTheHighestRateAndTheFlagChooses) {
  SensorBag b;
  b.lidars = {LidarStream{"/points", false}};
  b.imus = {ImuStream{"/imu_fast", 400.0}, ImuStream{"/imu_slow", 100.0}};
  const ResolvedConfig r = Resolve(b, "two_imus");
  EXPECT_EQ(r.config.input.imu_topic, "/imu_fast");
  EXPECT_NE(r.inferred[1].why.find("/imu_slow"), std::string::npos) << r.inferred[1].why;
  InferenceRequest chosen;
  chosen.imu_topic = "/imu_slow";
  const ResolvedConfig s = Resolve(b, "two_imus_flag", chosen);
  EXPECT_EQ(s.config.input.imu_topic, "/imu_slow");
  EXPECT_FALSE(Inferred(s, "input.imu_topic"));
  chosen.imu_topic = "/points";
  EXPECT_NE(ErrorOf(b, "two_imus_bad_flag", chosen).find("/points is not an IMU topic"),
            std::string::npos);
}

TEST(ConfigInference, TheLidarsBuiltInImuWinsOverAFasterOne) {
  SensorBag b = AviaBag();
  b.imus.push_back(ImuStream{"/imu/data", 400.0});
  EXPECT_EQ(Resolve(b, "built_in").config.input.imu_topic, "/livox/imu");
}

TEST(ConfigInference, TheLidarWithTheMostScansIsChosen) {
  SensorBag b = AviaBag();
  b.lidars.push_back(LidarStream{"/velodyne_points", false, "velodyne"});
  b.lidars[0].topic = "/livox/lidar";
  // Equal counts: the CustomMsg topic wins the tie.
  EXPECT_EQ(Resolve(b, "two_lidars").config.input.lidar_topic, "/livox/lidar");
  InferenceRequest chosen;
  chosen.lidar_topic = "/velodyne_points";
  const ResolvedConfig r = Resolve(b, "two_lidars_flag", chosen);
  EXPECT_EQ(r.config.input.lidar_topic, "/velodyne_points");
  EXPECT_EQ(r.config.input.lidar_format, io::LidarFormat::kPointCloud2);
}

// Without an IMU topic the bag runs the LiDAR alone, said in a warning; an IMU asked for by
// name that the bag lacks is refused.
TEST(ConfigInference, ABagWithoutAnImuRunsTheLidarAlone) {
  SensorBag b;
  const ResolvedConfig r = Resolve(b, "no_imu");
  EXPECT_TRUE(r.config.odometry.lidar_only.enabled);
  EXPECT_TRUE(r.config.input.imu_topic.empty());
  EXPECT_TRUE(r.config.odometry.T_imu_lidar.isApprox(Eigen::Isometry3d::Identity()));
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("running the LiDAR alone"), std::string::npos);
  EXPECT_NE(r.yaml.find("imu_topic: none"), std::string::npos);
  EXPECT_TRUE(ParseConfig(r.yaml, "back.yaml").odometry.lidar_only.enabled);
  InferenceRequest named;
  named.imu_topic = "/imu/data";
  EXPECT_NE(ErrorOf(b, "no_imu_named", named).find("/imu/data"), std::string::npos);
}

TEST(ConfigInference, ABagWithoutALidarIsRefused) {
  SensorBag b = AviaBag();
  b.lidars.clear();
  EXPECT_NE(ErrorOf(b, "no_lidar").find("has no LiDAR topic"), std::string::npos);
}

TEST(ConfigInference, TheAccelerometerUnitComesFromTheStillStart) {
  SensorBag b = AviaBag();
  b.imus[0].in_g = false;  // m/s^2
  EXPECT_EQ(Resolve(b, "unit_ms2").config.input.imu_acc_scale, 1.0);
  b.imus[0].in_g = true;
  EXPECT_EQ(Resolve(b, "unit_g").config.input.imu_acc_scale, io::kStandardGravity);
  b.imus[0].in_g = false;
  b.imus[0].gravity = 4.0;  // neither 1 nor 9.8
  const std::string error = ErrorOf(b, "unit_neither");
  EXPECT_NE(error.find("cannot tell the accelerometer's unit"), std::string::npos) << error;
  EXPECT_NE(error.find("input.imu_acc_unit"), std::string::npos) << error;
}

TEST(ConfigInference, TransformsAreChainedThroughABaseFrame) {
  SensorBag b = AviaBag();
  const io::FrameTransform base_imu = Transform("base", "imu", Eigen::Vector3d(1, 2, 3), 0.3);
  const io::FrameTransform base_lidar =
      Transform("/base", "lidar", Eigen::Vector3d(-1, 0, 2), -0.4);
  b.tf_static = {base_imu, base_lidar};
  const Eigen::Isometry3d want = base_imu.T_parent_child.inverse() * base_lidar.T_parent_child;
  const ResolvedConfig r = Resolve(b, "chain");
  EXPECT_TRUE(r.config.odometry.T_imu_lidar.isApprox(want, 1e-12));
  EXPECT_NE(r.inferred.back().why.find("/tf_static, imu -> lidar"), std::string::npos);
}

TEST(ConfigInference, TransformsThatDoNotJoinTheFramesWarnAndFallBack) {
  SensorBag b = AviaBag();
  b.tf_static = {Transform("base", "camera", Eigen::Vector3d(1, 0, 0))};
  // The Livox LiDAR's own IMU: its factory extrinsic, from config/avia.yaml.
  const ResolvedConfig r = Resolve(b, "no_chain");
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("no chain of transforms"), std::string::npos) << r.warnings[0];
  EXPECT_TRUE(r.config.odometry.T_imu_lidar.translation().isApprox(
      Eigen::Vector3d(0.04165, 0.02326, -0.0284)));
  // An IMU of its own: nothing to fall back on but the identity, said loudly.
  b.lidars = {LidarStream{"/points", false}};
  b.imus = {ImuStream{"/imu", 400.0}};
  const ResolvedConfig s = Resolve(b, "no_chain_external");
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_NE(s.warnings[1].find("IDENTITY"), std::string::npos) << s.warnings[1];
  EXPECT_TRUE(s.config.odometry.T_imu_lidar.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(ConfigInference, ASharedFrameIdSaysNothingOfTheOffset) {
  SensorBag b = AviaBag();
  b.tf_static.clear();
  b.imus[0].frame_id = "/lidar";  // as livox_ros_driver stamps its IMU (tf1 style)
  const ResolvedConfig r = Resolve(b, "shared_frame");
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_TRUE(r.config.odometry.T_imu_lidar.translation().isApprox(
      Eigen::Vector3d(0.04165, 0.02326, -0.0284)));
}

TEST(ConfigInference, TheLidarKindPicksTheShippedConfig) {
  SensorBag mid360 = AviaBag();
  mid360.lidars[0].all_around = true;
  mid360.tf_static.clear();
  const ResolvedConfig m = Resolve(mid360, "mid360");
  EXPECT_EQ(m.config.name, "mid360");
  EXPECT_TRUE(m.config.odometry.T_imu_lidar.translation().isApprox(
      Eigen::Vector3d(-0.011, -0.02329, 0.04412)));
  SensorBag spinning;
  spinning.lidars = {LidarStream{"/velodyne_points", false, "velodyne"}};
  spinning.imus = {ImuStream{"/imu/data", 400.0}};
  spinning.tf_static = {Transform("imu", "velodyne", Eigen::Vector3d(0, 0, 0.45))};
  const ResolvedConfig v = Resolve(spinning, "spinning");
  EXPECT_EQ(v.config.name, "velodyne");
  EXPECT_EQ(v.config.input.lidar_format, io::LidarFormat::kPointCloud2);
  EXPECT_EQ(v.config.input.cloud.time, io::TimeConvention::kVelodyne);
  EXPECT_EQ(v.config.input.imu_acc_scale, 1.0);
}

TEST(ConfigInference, ALivoxLidarWithAnExternalImuTakesTheExternalImusFigures) {
  SensorBag b = AviaBag();
  b.imus = {ImuStream{"/imu/data", 400.0, false, "imu"}};
  const ResolvedConfig r = Resolve(b, "external_imu");
  EXPECT_EQ(r.config.name, "avia");
  EXPECT_DOUBLE_EQ(r.config.odometry.imu.acc_noise, 0.0132);  // config/velodyne.yaml's
}

TEST(ConfigInference, WithoutTheShippedConfigsTheDefaultsAreUsedAndSaid) {
  InferenceRequest request;
  request.config_dir = "/nonexistent";
  request.bag = TempBag("no_shipped");
  testing::WriteSensorBag(request.bag, AviaBag());
  const ResolvedConfig r = ResolveConfig(request);
  std::filesystem::remove(request.bag);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("the shipped configs are not in /nonexistent"), std::string::npos);
  EXPECT_EQ(r.config.input.imu_topic, "/livox/imu");  // what the bag tells is still read
  EXPECT_TRUE(
      r.config.odometry.T_imu_lidar.translation().isApprox(Eigen::Vector3d(0.1, -0.2, 0.3)));
}

TEST(ConfigInference, AConfigThatLeavesSensorKeysOutGetsOnlyThose) {
  const std::string config = TempBag("partial") + ".yaml";
  std::ofstream(config) << "input:\n  lidar_topic: /livox/lidar\n  imu_topic: /livox/imu\n"
                           "  lidar_format: livox\n  point_time: auto\nestimator:\n  mode: angle\n";
  InferenceRequest request;
  request.config = config;
  const ResolvedConfig r = Resolve(AviaBag(), "partial", request);
  std::filesystem::remove(config);
  std::vector<std::string> keys;
  for (const InferredKey& k : r.inferred) keys.push_back(k.key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"input.imu_acc_unit", "extrinsics.imu_lidar.translation",
                                      "extrinsics.imu_lidar.rotation"}));
  EXPECT_EQ(r.config.odometry.estimator.mode, Mode::kAngle);
  // A key it leaves out that the bag cannot tell keeps the reader's default, not avia.yaml's.
  const Config defaults;
  EXPECT_EQ(r.config.odometry.preprocess.min_range, defaults.odometry.preprocess.min_range);
}

TEST(ConfigInference, HalfAnExtrinsicInAConfigIsRefused) {
  const std::string config = TempBag("half") + ".yaml";
  std::ofstream(config) << "extrinsics:\n  imu_lidar:\n    translation: [0, 0, 0]\n";
  InferenceRequest request;
  request.config = config;
  const std::string error = ErrorOf(AviaBag(), "half", request);
  std::filesystem::remove(config);
  EXPECT_NE(error.find("or neither"), std::string::npos) << error;
}

TEST(ConfigInference, ACompleteConfigIsNotProbed) {
  InferenceRequest request;
  request.bag = "/nonexistent.bag";  // never opened
  request.config = std::string(EALIO_SOURCE_DIR) + "/config/botanic_garden_avia.yaml";
  request.overrides = {{"input.start", YamlNumber(2.5)}};
  const ResolvedConfig r = ResolveConfig(request);
  EXPECT_TRUE(r.inferred.empty());
  const Config original = LoadConfig(request.config);
  EXPECT_EQ(r.config.input.start, 2.5);
  // The rotation read from the file's own digits: the same matrix to the last bit.
  EXPECT_EQ(r.config.T_imu_gt.matrix(), original.T_imu_gt.matrix());
}

TEST(ConfigInference, ConfigUsedReadsBackToItself) {
  const ResolvedConfig r = Resolve(AviaBag(), "read_back");
  const Config again = ParseConfig(r.yaml, "config_used.yaml");
  const std::vector<ConfigEntry> a = ConfigEntries(r.config), b = ConfigEntries(again);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].value, b[i].value) << a[i].key;
  EXPECT_NE(r.yaml.find("# inferred: "), std::string::npos);
}

// The writer knows every key the reader does: the shipped files list them all.
TEST(ConfigWriter, WritesEveryKeyOfTheShippedConfigsInTheirOrder) {
  for (const char* name : {"avia", "mid360", "velodyne", "botanic_garden_vlp16"}) {
    const std::string path = std::string(EALIO_SOURCE_DIR) + "/config/" + name + ".yaml";
    std::vector<std::string> file_keys, written_keys;
    for (const auto& [key, value] : YamlReader(path).LeafTexts()) file_keys.push_back(key);
    for (const ConfigEntry& e : ConfigEntries(LoadConfig(path))) written_keys.push_back(e.key);
    EXPECT_EQ(file_keys, written_keys) << name;
  }
}

TEST(ConfigWriter, NumbersReadBackToTheSameDouble) {
  for (double v : {0.04165, 1e-6, 9.80665, 1.0 / 3.0, -0.0284, 4194304.0, 0.1 + 0.2}) {
    EXPECT_EQ(std::strtod(YamlNumber(v).c_str(), nullptr), v) << YamlNumber(v);
  }
  EXPECT_EQ(YamlNumber(0.04165), "0.04165");
}

}  // namespace
}  // namespace ealio::lio
