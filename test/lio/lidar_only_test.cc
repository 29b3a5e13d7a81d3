// The LiDAR-only mode: a constant-velocity motion model in the IMU's place
// (lio/constant_velocity.h), on the simulated demo and on hand-made motions.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/so3.h"
#include "eval/evaluate.h"
#include "lio/constant_velocity.h"
#include "lio/undistort.h"
#include "sim_fixture.h"

namespace ealio::lio {
namespace {

using testing::RunOdometry;
using testing::ShortDemoSequence;
using testing::SimConfig;
using testing::Trajectory;

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Vector3d& rotation_vector) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = so3::Exp(rotation_vector);
  T.translation() = p;
  return T;
}

Config LidarOnlyConfig(Mode mode) {
  Config config = ParseConfig(
      [] {
        std::ifstream in(std::string(EALIO_SOURCE_DIR) + "/config/sim_avia.yaml");
        std::stringstream ss;
        ss << in.rdbuf();
        std::string text = ss.str();
        const std::string key = "  imu_topic: /livox/imu";
        text.replace(text.find(key), key.size(), "  imu_topic: none");
        return text;
      }(),
      "sim_avia_lidar_only.yaml");
  ApplyMode(mode, &config.odometry);
  return config;
}

TEST(ConstantVelocityModel, ExtrapolatesTheLastInterval) {
  ConstantVelocityModel m;
  EXPECT_FALSE(m.started());
  const Eigen::Isometry3d a = Pose({1, 2, 3}, {0.1, 0.2, 0.3});
  m.Add(10.0, a);
  EXPECT_TRUE(m.started());
  EXPECT_FALSE(m.has_velocity());
  EXPECT_TRUE(m.Predict(10.5).isApprox(a));  // at rest until a second pose

  const Eigen::Isometry3d delta = Pose({0.3, -0.1, 0.05}, {0.0, 0.0, 0.2});
  m.Add(10.1, a * delta);
  ASSERT_TRUE(m.has_velocity());
  // One more interval of the same length repeats the motion exactly.
  EXPECT_TRUE(m.Predict(10.2).isApprox(a * delta * delta, 1e-12));
  EXPECT_TRUE(m.Motion(0.1).isApprox(delta, 1e-12));
  EXPECT_TRUE(m.VelocityWorld().isApprox((a * delta).linear() * Eigen::Vector3d(3, -1, 0.5)));
  m.Reset();
  EXPECT_FALSE(m.started());
}

TEST(ConstantVelocityModel, UndistortsAScanByItsTwist) {
  ConstantVelocityModel m;
  m.Add(0.0, Eigen::Isometry3d::Identity());
  m.Add(0.1, Pose({0.2, 0.0, 0.0}, {0.0, 0.0, 0.1}));  // 2 m/s forward, 1 rad/s yaw
  const Eigen::Isometry3d T_imu_lidar = Pose({0.05, 0.0, 0.1}, {0.0, 0.02, 0.0});
  LidarScan scan;
  scan.time_begin = 0.1;
  scan.time_end = 0.2;
  for (double t : {0.1, 0.15, 0.2}) {
    LidarPoint p;
    p.p_lidar = Eigen::Vector3f(5.0f, 1.0f, -0.5f);
    p.time = t;
    scan.points.push_back(p);
  }
  const std::vector<Eigen::Vector3d> out = UndistortScan(scan, m, T_imu_lidar);
  ASSERT_EQ(out.size(), 3u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Eigen::Isometry3d expected =
        T_imu_lidar.inverse() * m.Motion(scan.points[i].time - 0.2) * T_imu_lidar;
    EXPECT_TRUE(out[i].isApprox(expected * scan.points[i].p_lidar.cast<double>(), 1e-6));
  }
  EXPECT_TRUE(out[2].isApprox(scan.points[2].p_lidar.cast<double>(), 1e-6));  // at the end
  EXPECT_GT((out[0] - out[2]).norm(), 0.1);  // 0.1 s earlier: moved by the twist
}

class LidarOnlyModes : public ::testing::TestWithParam<Mode> {};

// Without the IMU every scan is estimated from the first one on, the degeneracy stage scores
// them as with the IMU, and the demo is tracked within its bound of 0.10 m.
TEST_P(LidarOnlyModes, TracksTheShortDemoSequence) {
  const Config config = LidarOnlyConfig(GetParam());
  ASSERT_TRUE(config.odometry.lidar_only.enabled);
  ASSERT_TRUE(config.input.imu_topic.empty());
  const std::vector<Estimate> estimates = RunOdometry(ShortDemoSequence().output.bag, config);
  EXPECT_GE(estimates.size(), 68u);  // 7 s at 10 Hz, no initialisation window
  int registered = 0, scored = 0;
  for (const Estimate& e : estimates) {
    registered += e.lidar_used;
    scored += e.has_degeneracy;
    if (e.has_degeneracy) {
      EXPECT_TRUE(std::isfinite(e.degeneracy.assessment.s_deg));
      EXPECT_GE(e.degeneracy.assessment.s_deg, 0.0);
      EXPECT_LE(e.degeneracy.assessment.s_deg, 1.0);
    }
    EXPECT_TRUE(e.gravity_world.isZero());  // unknown without an IMU
  }
  // The first scan is the map; the second may find too few matches in one scan of the Avia's
  // pattern; the rest are registered.
  EXPECT_GE(registered, static_cast<int>(estimates.size()) - 2);
  EXPECT_EQ(scored, registered);
  eval::EvalParams params;
  params.compute_rpe = false;
  const double rmse =
      eval::Evaluate(Trajectory(estimates), ShortDemoSequence().ground_truth, params)
          .ape.trans.rmse;
  EXPECT_LT(rmse, 0.10);
}

INSTANTIATE_TEST_SUITE_P(AllModes, LidarOnlyModes,
                         ::testing::Values(Mode::kBaseline, Mode::kAngle, Mode::kFull),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(LidarOnly, IgnoresImuSamplesAndIsDeterministic) {
  const Config config = LidarOnlyConfig(Mode::kFull);
  const std::vector<Estimate> a = RunOdometry(ShortDemoSequence().output.bag, config);
  Config with_imu = config;  // the reader now yields the IMU too; the odometry must not use it
  with_imu.input.imu_topic = "/livox/imu";
  const std::vector<Estimate> b = RunOdometry(ShortDemoSequence().output.bag, with_imu);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].time, b[i].time);
    EXPECT_EQ(a[i].state.p_world_imu, b[i].state.p_world_imu);
    EXPECT_EQ(a[i].state.q_world_imu.coeffs(), b[i].state.q_world_imu.coeffs());
  }
}

TEST(LidarOnly, ConfigNeedsNoImuUnitAndChecksItsKeys) {
  const char* text =
      "input: {lidar_topic: /velodyne_points, lidar_format: pointcloud2, imu_topic: none}\n"
      "extrinsics:\n  imu_lidar: {translation: [0, 0, 0], rotation: [0, 0, 0, 1]}\n"
      "lidar_only: {acceleration_sigma: 1.0, angular_acceleration_sigma: 0.5, max_rounds: 6,"
      " coarse_scale: 1.0}\n";
  const Config c = ParseConfig(text, "lo.yaml");
  EXPECT_TRUE(c.odometry.lidar_only.enabled);
  EXPECT_EQ(c.odometry.lidar_only.max_rounds, 6);
  EXPECT_EQ(c.odometry.lidar_only.coarse_scale, 1.0);
  Odometry no_coarse(c.odometry);  // coarse_scale 1: no coarse level, still valid
  std::string bad = text;
  bad.replace(bad.find("max_rounds: 6"), 13, "max_rounds: 0");
  EXPECT_THROW(ParseConfig(bad, "lo.yaml"), ConfigError);
  bad = text;
  bad.replace(bad.find("acceleration_sigma: 1.0"), 23, "acceleration_sigma: -1");
  EXPECT_THROW(ParseConfig(bad, "lo.yaml"), ConfigError);
}

}  // namespace
}  // namespace ealio::lio
