// The simulator drives only what a real platform could: a path it cannot turn on is
// refused naming its waypoints, a turn too sharp for the speed is slowed for, and the ground
// truth and the IMU then stay within the style's limits, shipped scenes included.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/constants.h"
#include "sim/imu_model.h"
#include "sim/platform_limits.h"
#include "sim/scene_loader.h"
#include "sim/sequence.h"
#include "sim/sim_error.h"
#include "sim/trajectory.h"
#include "test/common/files.h"

namespace ealio::sim {
namespace {

namespace fs = std::filesystem;

// A loop whose far end doubles back on itself: waypoints 7, 8, 9 are a hairpin.
const char* kHairpinScene =
    "name: hairpin\nbounds: [-40, -30, 130, 30]\nground: {resolution: 1.0}\ntrajectories:\n"
    "  loop:\n    waypoints: [[0, -1], [20, -1], [40, -1], [60, -1], [80, -1], [95, -1],\n"
    "                [102, -1], [108, -1], [112, 4], [108, 1], [90, 1], [60, 1], [30, 1],\n"
    "                [0, 1], [-10, 12], [-25, 0], [-10, -12]]\n";

TEST(PlatformLimits, HairpinIsRefusedNamingItsWaypoints) {
  const std::string file = ealio::testing::FreshTempDir("ealio_sim_test_", "hairpin") + "/my.yaml";
  std::ofstream(file) << kHairpinScene;
  try {
    LoadSceneFile(file);
    FAIL() << "a hairpin was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find("trajectories.loop"), std::string::npos) << what;
    EXPECT_NE(what.find("the path reverses between waypoints 7 [108, -1] and 9 [108, 1]"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("the wheeled platform's minimum is 0.3 m"), std::string::npos) << what;
  }
}

TEST(PlatformLimits, RefusesSpeedsAndRampsBeyondThePlatform) {
  TrajectoryParams p;
  p.waypoints = {{0, 0}, {40, 0}, {40, 30}, {0, 30}};
  p.cruise_speed = 2.5;
  EXPECT_THROW(Trajectory(p, TerrainParams(), 1), SimError);  // NOLINT
  p.cruise_speed = 1.5;
  p.accel_duration = 0.5;
  EXPECT_THROW(Trajectory(p, TerrainParams(), 1), SimError);  // NOLINT
}

// A long loop with tight but drivable U-turns (radius about 0.6 m) at a brisk walk.
TrajectoryParams TightTurns(MotionStyle style) {
  TrajectoryParams p;
  p.waypoints = {{-30, -2}, {0, -2}, {30, -2}, {33, -1.2}, {34, 0},  {33, 1.2},
                 {30, 2},   {0, 2},  {-30, 2}, {-33, 1.2}, {-34, 0}, {-33, -1.2}};
  p.cruise_speed = 1.8;
  p.style = style;
  return p;
}

TerrainParams Hills() {
  TerrainParams t;
  t.slope_x = 0.02;
  t.undulations.push_back({0.4, 30.0, 0.3, 0.0});
  return t;
}

double Heading(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d x = T.linear().col(0);
  return std::atan2(x.y(), x.x());
}

class TightTurn : public ::testing::TestWithParam<MotionStyle> {};

// At the cruise speed the turns would break the limits; the platform slows for them, and the
// limits hold on the poses, on the exact IMU and on the driven motion.
TEST_P(TightTurn, IsSlowedSoTheLimitsHold) {
  const TrajectoryParams p = TightTurns(GetParam());
  const Trajectory traj(p, Hills(), 3);
  const PlatformLimits& l = traj.limits();
  const double v2k = p.cruise_speed * p.cruise_speed / traj.min_turn_radius();
  ASSERT_TRUE(v2k > l.lateral_acceleration || p.cruise_speed / traj.min_turn_radius() > l.yaw_rate)
      << "the turn is not tight enough to need slowing";
  ASSERT_GE(traj.min_turn_radius(), l.min_turn_radius);
  const double duration = 120.0;
  EXPECT_GE(traj.SlowedTurns(duration), 2);
  const ImuSimulator imu(Bmi088(), Eigen::Isometry3d::Identity(), 1);
  const double dt = 0.005;
  double max_pose_yaw_rate = 0.0, max_imu_yaw_rate = 0.0, max_imu_horizontal = 0.0;
  double max_lateral = 0.0;
  Eigen::Isometry3d previous = traj.Pose(0.0);
  for (double t = dt; t <= duration; t += dt) {
    const Eigen::Isometry3d pose = traj.Pose(t);
    double turn = Heading(pose) - Heading(previous);
    turn = std::remainder(turn, 2.0 * kPi);
    max_pose_yaw_rate = std::max(max_pose_yaw_rate, std::abs(turn) / dt);
    previous = pose;
    const Kinematics k = traj.Evaluate(t);
    const ImuSample s = imu.Exact(k);
    const Eigen::Matrix3d R = k.q_world_body.toRotationMatrix();
    max_imu_yaw_rate = std::max(max_imu_yaw_rate, std::abs((R * s.gyro).z()));
    const Eigen::Vector3d a = R * s.acc + Eigen::Vector3d(0, 0, -kGravity);
    max_imu_horizontal = std::max(max_imu_horizontal, a.head<2>().norm());
    const Eigen::Vector2d v = k.v_world.head<2>();
    if (v.norm() > 1e-3) {
      const Eigen::Vector2d across(-v.y() / v.norm(), v.x() / v.norm());
      max_lateral = std::max(max_lateral, std::abs(across.dot(k.a_world.head<2>())));
    }
    // The poses and the jets are one motion: the pose moves as the velocity says.
    if (std::fmod(t, 0.5) < dt) {
      const Eigen::Vector3d fd =
          (traj.Pose(t + 1e-5).translation() - traj.Pose(t - 1e-5).translation()) / 2e-5;
      ASSERT_NEAR((fd - k.v_world).norm(), 0.0, 1e-5) << t;
    }
  }
  EXPECT_LE(max_pose_yaw_rate, l.yaw_rate);
  EXPECT_LE(max_imu_yaw_rate, l.yaw_rate);
  EXPECT_LE(max_lateral, l.lateral_acceleration);
  EXPECT_LE(max_imu_horizontal, std::hypot(l.lateral_acceleration, l.longitudinal_acceleration));
  EXPECT_GT(max_lateral, 0.3 * l.lateral_acceleration);  // slowed, not crawling
  const MotionMaxima m = MeasureMotion(traj, duration, dt);
  EXPECT_EQ(ExceededLimits(m, l), "");
  EXPECT_NEAR(m.lateral_acceleration, max_lateral, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Styles, TightTurn,
                         ::testing::Values(MotionStyle::kWheeled, MotionStyle::kHandheld));

// A path the limits allow at its speed is driven exactly as the plain profile: no slowing.
TEST(PlatformLimits, GentleLoopIsNotSlowed) {
  TrajectoryParams p = TightTurns(MotionStyle::kWheeled);
  p.cruise_speed = 0.8;
  const Trajectory traj(p, Hills(), 3);
  EXPECT_EQ(traj.SlowedTurns(1e9), 0);
}

std::vector<std::string> SceneFiles() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(DefaultConfigDir() + "/scenes")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Every shipped trajectory, over 200 s (a lap or more), as either style.
TEST(PlatformLimits, ShippedScenesKeepTheLimits) {
  for (const std::string& file : SceneFiles()) {
    const SceneSpec spec = LoadSceneFile(file);
    for (const auto& [name, params] : spec.trajectories) {
      SCOPED_TRACE(spec.name + "/" + name);
      const Trajectory traj(params, spec.terrain, 1);
      const MotionMaxima m = MeasureMotion(traj, 200.0, 0.02);
      EXPECT_EQ(ExceededLimits(m, traj.limits()), "");
    }
  }
}

// meta.yaml records the driven maxima and the limits, as GenerateSequence returns them.
TEST(PlatformLimits, MetaRecordsTheMaxima) {
  SequenceSpec s;
  s.name = "demo_limits";
  s.scene = "demo";
  s.duration = 8.0;
  s.noise = false;
  const SequenceOutput out =
      GenerateSequence(s, ealio::testing::FreshTempDir("ealio_sim_test_", "limits_meta"),
                       std::string(EALIO_SOURCE_DIR) + "/config");
  const std::string meta = ealio::testing::ReadWholeFile(out.meta);
  for (const char* key :
       {"motion:", "  style: wheeled", "  max_speed: ", "  max_yaw_rate: ",
        "  max_yaw_acceleration: ", "  max_lateral_acceleration: ",
        "  max_longitudinal_acceleration: ", "  max_horizontal_acceleration: ", "  max_jerk: ",
        "  min_turn_radius: ", "  limits: {speed: 2, yaw_rate: 2,"}) {
    EXPECT_NE(meta.find(key), std::string::npos) << key << "\n" << meta;
  }
  EXPECT_GT(out.motion.speed, 0.3);
  EXPECT_GT(out.motion.yaw_rate, 0.01);
  EXPECT_EQ(ExceededLimits(out.motion, out.limits), "");
  const size_t at = meta.find("  max_yaw_rate: ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(std::stod(meta.substr(at + 16)), out.motion.yaw_rate, 1e-9);
}

}  // namespace
}  // namespace ealio::sim
