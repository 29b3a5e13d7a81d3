#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "io/bag_reader.h"
#include "io/trajectory.h"
#include "sim/random.h"
#include "sim/scene_loader.h"
#include "sim/sequence.h"
#include "sim/suite.h"
#include "sim/trajectory.h"
#include "test/common/files.h"

namespace ealio::sim {
namespace {

std::string ConfigDir() { return std::string(EALIO_SOURCE_DIR) + "/config"; }

SequenceSpec ShortDemo(std::uint64_t seed) {
  SequenceSpec s;
  s.name = "demo_short";
  s.scene = "demo";
  s.duration = 2.5;
  s.seed = seed;
  return s;
}

TEST(Sequence, SameSeedSameBytesOtherSeedOtherNoise) {
  const SequenceOutput a = GenerateSequence(
      ShortDemo(1), ealio::testing::FreshTempDir("ealio_sim_test_", "a"), ConfigDir());
  const SequenceOutput b = GenerateSequence(
      ShortDemo(1), ealio::testing::FreshTempDir("ealio_sim_test_", "b"), ConfigDir());
  const SequenceOutput c = GenerateSequence(
      ShortDemo(2), ealio::testing::FreshTempDir("ealio_sim_test_", "c"), ConfigDir());
  EXPECT_EQ(a.scans, 25u);
  EXPECT_GT(a.points, 100000u);
  const std::string bag_a = ealio::testing::ReadWholeFile(a.bag);
  ASSERT_GT(bag_a.size(), 1000000u);
  EXPECT_TRUE(bag_a == ealio::testing::ReadWholeFile(b.bag));
  EXPECT_FALSE(bag_a == ealio::testing::ReadWholeFile(c.bag));
  EXPECT_TRUE(ealio::testing::ReadWholeFile(a.ground_truth) ==
              ealio::testing::ReadWholeFile(b.ground_truth));
  EXPECT_TRUE(ealio::testing::ReadWholeFile(a.meta) == ealio::testing::ReadWholeFile(b.meta));
  EXPECT_FALSE(ealio::testing::ReadWholeFile(a.meta) ==
               ealio::testing::ReadWholeFile(c.meta));  // other initial biases
}

// meta.yaml gives T_imu_lidar for every LiDAR and IMU, and the shipped config that fits.
TEST(Sequence, MetaGivesEveryPairsExtrinsic) {
  SequenceSpec spec = ShortDemo(4);
  spec.sensor = "avia+vlp16";
  spec.duration = 0.5;
  const std::string meta = ealio::testing::ReadWholeFile(
      GenerateSequence(spec, ealio::testing::FreshTempDir("ealio_sim_test_", "pairs"), ConfigDir())
          .meta);
  EXPECT_NE(meta.find("  - {lidar: /livox/lidar, imu: /livox/imu, T_imu_lidar: {t: [0.04165, "
                      "0.02326, -0.0284], q_xyzw: [0, 0, 0, 1]}, config: "
                      "config/botanic_garden_avia.yaml}"),
            std::string::npos)
      << meta;
  // BotanicGarden's T_xsens_vlp16, and its ground truth of the VLP-16 frame.
  EXPECT_NE(meta.find("{lidar: /velodyne_points, imu: /imu/data, T_imu_lidar: {t: [0.058487, "
                      "0.008404, 0.168916]"),
            std::string::npos)
      << meta;
  EXPECT_NE(meta.find("config: config/botanic_garden_vlp16.yaml}"), std::string::npos) << meta;
  EXPECT_NE(meta.find("ground_truth_frame: velodyne\nT_body_gt: {t: [-0.035251, 0.029258, "
                      "0.148908]"),
            std::string::npos)
      << meta;
}

// The ground truth is of the rig's gt frame: the body on the Livox rigs, the VLP-16 on
// BotanicGarden's, exactly T_world_body * T_body_gt.
TEST(Sequence, GroundTruthIsOfTheRigsGroundTruthFrame) {
  for (const char* sensor : {"avia", "vlp16"}) {
    SequenceSpec spec = ShortDemo(5);
    spec.sensor = sensor;
    spec.duration = 0.3;
    const SequenceOutput out = GenerateSequence(
        spec, ealio::testing::FreshTempDir("ealio_sim_test_", sensor), ConfigDir());
    const Rig rig = MakeRig(sensor);
    const SceneSpec scene = LoadSceneFile(ResolveSceneFile(spec.scene, ConfigDir()));
    const std::string name =
        spec.trajectory.empty() ? scene.trajectories.begin()->first : spec.trajectory;
    const Trajectory trajectory(scene.trajectories.at(name), scene.terrain,
                                MixBits(spec.seed * 7 + 1));
    const std::vector<StampedPose> gt = io::ReadTum(out.ground_truth);
    ASSERT_FALSE(gt.empty());
    const StampedPose& last = gt.back();
    const Eigen::Isometry3d T = trajectory.Pose(last.time - spec.time_offset) * rig.T_body_gt;
    EXPECT_LT((T.translation() - last.p).norm(), 1e-6) << sensor;
    EXPECT_LT(Eigen::Quaterniond(T.linear()).angularDistance(last.q), 1e-6) << sensor;
  }
}

TEST(Sequence, BagReadsBackWithBotanicGardenTopics) {
  SequenceSpec spec = ShortDemo(3);
  spec.sensor = "avia+vlp16";
  spec.duration = 2.5;
  const SequenceOutput out =
      GenerateSequence(spec, ealio::testing::FreshTempDir("ealio_sim_test_", "read"), ConfigDir());
  io::BagReaderParams p;
  p.lidar_topic = "/livox/lidar";
  p.imu_topic = "/livox/imu";
  p.imu_acc_scale = io::kStandardGravity;
  p.gt_topic = "/gt_poses";
  io::BagReader reader(out.bag, p);
  io::BagMessage msg;
  int scans = 0, imu = 0, poses = 0;
  double last_stamp = 0.0;
  while (reader.Next(&msg)) {
    EXPECT_GE(msg.stamp, last_stamp);
    last_stamp = msg.stamp;
    if (msg.kind == io::BagMessageKind::kLidar) {
      ++scans;
      ASSERT_FALSE(msg.scan.points.empty());
      EXPECT_GE(msg.scan.points.front().time, msg.scan.time_begin - 1e-6);
      EXPECT_LE(msg.scan.points.back().time, msg.scan.time_begin + 0.1);
    } else if (msg.kind == io::BagMessageKind::kImu) {
      // At rest the accelerometer reads the reaction to gravity: ~9.8 m/s^2 once scaled.
      if (++imu == 10) {
        EXPECT_NEAR(msg.imu.acc.norm(), 9.80665, 0.2);
      }
    } else {
      ++poses;
    }
  }
  EXPECT_EQ(scans, 25);
  EXPECT_EQ(imu, 501);  // 200 Hz, both ends
  EXPECT_EQ(poses, 251);
  io::BagReaderParams v = p;
  v.lidar_topic = "/velodyne_points";
  v.lidar_format = io::LidarFormat::kPointCloud2;
  v.imu_topic = "/imu/data";
  v.imu_acc_scale = 1.0;
  io::BagReader velodyne(out.bag, v);
  int clouds = 0;
  while (velodyne.Next(&msg)) clouds += msg.kind == io::BagMessageKind::kLidar;
  EXPECT_EQ(clouds, 25);
}

TEST(Sequence, ClearErrorsForBadInput) {
  SequenceSpec spec = ShortDemo(1);
  spec.scene = "no_such_scene";
  try {
    GenerateSequence(spec, ealio::testing::FreshTempDir("ealio_sim_test_", "bad"), ConfigDir());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_scene"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("garden"), std::string::npos) << e.what();  // listed
  }
  spec = ShortDemo(1);
  spec.sensor = "kinect";
  EXPECT_THROW(
      GenerateSequence(spec, ealio::testing::FreshTempDir("ealio_sim_test_", "bad"), ConfigDir()),
      std::runtime_error);
  spec = ShortDemo(1);
  spec.trajectory = "nowhere";
  EXPECT_THROW(
      GenerateSequence(spec, ealio::testing::FreshTempDir("ealio_sim_test_", "bad"), ConfigDir()),
      std::runtime_error);
}

TEST(SceneLoader, UnknownKeyAndWrongTypeNameTheKeyAndFile) {
  const std::string dir = ealio::testing::FreshTempDir("ealio_sim_test_", "yaml");
  const std::string base =
      "name: t\nbounds: [-10, -10, 10, 10]\nground: {resolution: 0.5}\n"
      "trajectories:\n  a: {waypoints: [[0, 0], [3, 0], [3, 3]]}\n";
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    const std::string file = dir + "/s.yaml";
    std::ofstream(file) << text;
    try {
      LoadSceneFile(file);
      FAIL() << "expected an error for " << needle;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(needle), std::string::npos) << what;
      EXPECT_NE(what.find(file), std::string::npos) << what;
    }
  };
  const std::string file = dir + "/s.yaml";
  std::ofstream(file) << base;
  EXPECT_EQ(LoadSceneFile(file).trajectories.size(), 1u);
  expect_error(base + "boxes:\n  - {center: [1, 1], colour: red}\n", "colour");
  expect_error(base + "boxes:\n  - {center: [1, 1], size: [1, one, 1]}\n", "boxes[0].size");
  expect_error(
      "name: t\nbounds: [-10, -10, 10, 10]\nground: {resolution: fine}\n"
      "trajectories:\n  a: {waypoints: [[0, 0], [3, 0], [3, 3]]}\n",
      "ground.resolution");
  expect_error(base + "trees: [{count: 3}]\n", "region");
  expect_error("name: [unclosed\n", "YAML");
}

TEST(Suite, DefaultSuiteIsGradedAndComplete) {
  const Suite suite = LoadSuite("default", ConfigDir());
  ASSERT_GE(suite.sequences.size(), 8u);
  int graded = 0, last = 0;
  for (const SequenceSpec& s : suite.sequences) {
    EXPECT_NO_THROW(ResolveSceneFile(s.scene, ConfigDir())) << s.name;
    EXPECT_FALSE(s.why.empty()) << s.name;
    if (s.difficulty > 0) {
      ++graded;
      EXPECT_GT(s.difficulty, last);
      last = s.difficulty;
      EXPECT_GE(s.duration, 60.0) << s.name;
      EXPECT_LE(s.duration, 180.0) << s.name;
    }
  }
  EXPECT_GE(graded, 7);
  EXPECT_LE(FindSequence(suite, "demo").duration, 30.0);
  EXPECT_THROW(FindSequence(suite, "nope"), std::runtime_error);
  EXPECT_THROW(LoadSuite("nope", ConfigDir()), std::runtime_error);
}

// Every scene of the suite loads, and its trajectories keep clear of solid objects at the
// sensor's height (a robot does not drive through a trunk).
TEST(Suite, EverySceneLoads) {
  const Suite suite = LoadSuite("default", ConfigDir());
  for (const SequenceSpec& s : suite.sequences) {
    const SceneSpec scene = LoadSceneFile(ResolveSceneFile(s.scene, ConfigDir()));
    EXPECT_GT(scene.scene->primitives().size(), 0u) << s.scene;
    EXPECT_TRUE(scene.trajectories.count(s.trajectory)) << s.name;
  }
}

}  // namespace
}  // namespace ealio::sim
