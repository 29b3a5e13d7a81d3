#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/preintegration.h"
#include "core/so3.h"
#include "sim/imu_model.h"
#include "sim/trajectory.h"

namespace ealio::sim {
namespace {

TerrainParams HillyTerrain() {
  TerrainParams t;
  t.slope_x = 0.02;
  t.undulations.push_back({0.4, 30.0, 0.5, 0.3});
  return t;
}

TrajectoryParams Loop(MotionStyle style) {
  TrajectoryParams p;
  p.waypoints = {{0, 0}, {12, -1}, {18, 6}, {10, 14}, {-2, 10}};
  p.style = style;
  p.static_duration = 2.0;
  return p;
}

class TrajectoryStyles : public ::testing::TestWithParam<MotionStyle> {};

// Velocity, acceleration and body rates against central differences of the pose.
TEST_P(TrajectoryStyles, DerivativesMatchNumericDifferences) {
  const Trajectory traj(Loop(GetParam()), HillyTerrain(), 5);
  const double h = 1e-4;
  for (double t : {3.1, 6.4, 9.7, 15.2, 27.9}) {  // away from the profile's joints
    const Kinematics k = traj.Evaluate(t);
    const Eigen::Isometry3d Tm = traj.Pose(t - h), T0 = traj.Pose(t), Tp = traj.Pose(t + h);
    EXPECT_LT((k.p_world - T0.translation()).norm(), 1e-12);
    const Eigen::Vector3d v = (Tp.translation() - Tm.translation()) / (2 * h);
    const Eigen::Vector3d a =
        (Tp.translation() - 2 * T0.translation() + Tm.translation()) / (h * h);
    EXPECT_LT((k.v_world - v).norm(), 1e-6) << t;
    EXPECT_LT((k.a_world - a).norm(), 1e-3) << t;
    const Eigen::Vector3d w = so3::Log(Tm.linear().transpose() * Tp.linear()) / (2 * h);
    EXPECT_LT((k.omega_body - w).norm(), 1e-6) << t;
    const Eigen::Vector3d alpha =
        (traj.Evaluate(t + h).omega_body - traj.Evaluate(t - h).omega_body) / (2 * h);
    EXPECT_LT((k.alpha_body - alpha).norm(), 1e-5) << t;
  }
}

INSTANTIATE_TEST_SUITE_P(Sim, TrajectoryStyles,
                         ::testing::Values(MotionStyle::kWheeled, MotionStyle::kHandheld));

TEST(Trajectory, StaticStartThenSpeedInRange) {
  const Trajectory traj(Loop(MotionStyle::kWheeled), HillyTerrain(), 5);
  const Kinematics k0 = traj.Evaluate(0.5), k1 = traj.Evaluate(1.9);
  EXPECT_EQ(k0.v_world.norm(), 0.0);
  EXPECT_EQ(k1.omega_body.norm(), 0.0);
  EXPECT_LT((k0.p_world - k1.p_world).norm(), 1e-12);
  for (double t = 10.0; t < 100.0; t += 0.7) {
    const double speed = traj.Evaluate(t).v_world.norm();
    EXPECT_GT(speed, 0.5) << t;
    EXPECT_LT(speed, 1.5) << t;
  }
  EXPECT_THROW(Trajectory(TrajectoryParams(), HillyTerrain(), 1), std::runtime_error);
}

TEST(ImuModel, StaticSpecificForceIsGravityReaction) {
  const Trajectory traj(Loop(MotionStyle::kWheeled), HillyTerrain(), 5);
  ImuModelParams m = XsensMti680g();
  m.noise = false;
  const ImuSimulator imu(m, Eigen::Isometry3d::Identity(), 1);
  const Kinematics k = traj.Evaluate(1.0);
  const ImuSample s = imu.Exact(k);
  const Eigen::Vector3d f = k.q_world_body.conjugate() * Eigen::Vector3d(0, 0, 9.80665);
  EXPECT_LT((s.acc - f).norm(), 1e-12);
  EXPECT_EQ(s.gyro.norm(), 0.0);
}

// Noiseless IMU samples, preintegrated by core over 10 s of driving, predict the ground
// truth: the IMU model and the trajectory's derivatives agree.
TEST(ImuModel, PreintegrationReproducesGroundTruth) {
  const Trajectory traj(Loop(MotionStyle::kWheeled), HillyTerrain(), 5);
  ImuModelParams m = XsensMti680g();
  m.noise = false;
  ImuSimulator imu(m, Eigen::Isometry3d::Identity(), 1);
  const double t0 = 4.0, t1 = 14.0;
  std::vector<ImuSample> samples;
  for (int k = static_cast<int>(t0 * m.rate); k <= static_cast<int>(t1 * m.rate); ++k) {
    samples.push_back(imu.Measure(traj.Evaluate(k / m.rate)));
  }
  Preintegration pre(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ImuNoiseParams());
  pre.IntegrateSamples(samples, t0, t1);
  const Kinematics a = traj.Evaluate(t0), b = traj.Evaluate(t1);
  NavState start;
  start.time = t0;
  start.q_world_imu = a.q_world_body;
  start.p_world_imu = a.p_world;
  start.v_world = a.v_world;
  const NavState end = pre.Predict(start);
  EXPECT_LT((end.p_world_imu - b.p_world).norm(), 1e-3);
  EXPECT_LT((end.v_world - b.v_world).norm(), 1e-3);
  EXPECT_LT(so3::LogQuat(end.q_world_imu.conjugate() * b.q_world_body).norm(), 1e-4);
  EXPECT_GT((b.p_world - a.p_world).norm(), 5.0);  // it did move
}

// A lever arm changes the measured acceleration by alpha x r + w x (w x r).
TEST(ImuModel, LeverArmAcceleration) {
  const Trajectory traj(Loop(MotionStyle::kHandheld), HillyTerrain(), 5);
  ImuModelParams m = XsensMti680g();
  m.noise = false;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.3, -0.2, 0.5);
  const ImuSimulator imu(m, T, 1);
  const double t = 8.3, h = 1e-4;
  // Numeric acceleration of the IMU origin, rotated into the (body-aligned) IMU frame.
  auto origin = [&](double s) { return traj.Pose(s) * T.translation(); };
  const Eigen::Vector3d a = (origin(t + h) - 2 * origin(t) + origin(t - h)) / (h * h);
  const Eigen::Matrix3d R = traj.Pose(t).linear();
  const Eigen::Vector3d f = R.transpose() * (a - Eigen::Vector3d(0, 0, -9.80665));
  EXPECT_LT((imu.Exact(traj.Evaluate(t)).acc - f).norm(), 2e-3);
}

TEST(ImuModel, NoiseStatisticsAndBiases) {
  const Trajectory traj(Loop(MotionStyle::kWheeled), HillyTerrain(), 5);
  const ImuModelParams m = Bmi088();
  ImuSimulator imu(m, Eigen::Isometry3d::Identity(), 3);
  EXPECT_GT(imu.initial_bias_acc().norm(), 0.0);
  EXPECT_GT(imu.initial_bias_gyro().norm(), 0.0);
  const Kinematics k = traj.Evaluate(1.0);  // static
  const ImuSample exact = ImuSimulator(m, Eigen::Isometry3d::Identity(), 3).Exact(k);
  const int n = 4000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double e = imu.Measure(k).gyro.x() - exact.gyro.x();
    sum += e, sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd, m.gyro_noise * std::sqrt(m.rate), 0.1 * m.gyro_noise * std::sqrt(m.rate));
  EXPECT_NEAR(mean, imu.initial_bias_gyro().x(), 5e-4);
  EXPECT_NE(imu.bias_gyro().x(), imu.initial_bias_gyro().x());  // the bias walked
  EXPECT_THROW(ImuPresetByName("mpu6050"), std::runtime_error);
}

}  // namespace
}  // namespace ealio::sim
