// Stops on a trajectory: exactly at rest for their duration (the IMU then reads gravity,
// bias and noise, as at the static start), reached and left with the start's smooth ramps,
// on the same path, and refused where the path cannot hold them.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/constants.h"
#include "sim/imu_model.h"
#include "sim/scene_loader.h"
#include "sim/trajectory.h"

namespace ealio::sim {
namespace {

// A long, thin loop: its straight sides leave only the speed profile in the horizontal
// acceleration, so the ramps can be measured there.
TrajectoryParams LongLoop() {
  TrajectoryParams p;
  p.waypoints = {{0, 0}, {40, 0}, {80, 0}, {120, 0}, {124, 6}, {120, 12}, {0, 12}, {-4, 6}};
  p.cruise_speed = 1.2;
  p.speed_variation = 0.2;
  p.static_duration = 3.0;
  p.accel_duration = 4.0;
  return p;
}

TrajectoryParams WithStop(double at, double duration) {
  TrajectoryParams p = LongLoop();
  p.stops.push_back({at, duration});
  return p;
}

TEST(TrajectoryStops, ExactlyAtRestForTheDuration) {
  const Trajectory traj(WithStop(50.0, 10.0), TerrainParams(), 5);
  const std::vector<StopWindow> windows = traj.StopWindows();
  ASSERT_EQ(windows.size(), 1u);
  const StopWindow& w = windows[0];
  EXPECT_DOUBLE_EQ(w.rest_begin - w.decel_begin, 4.0);
  EXPECT_DOUBLE_EQ(w.rest_end - w.rest_begin, 10.0);
  EXPECT_DOUBLE_EQ(w.accel_end - w.rest_end, 4.0);
  const Eigen::Isometry3d rest = traj.Pose(w.rest_begin);
  for (double t = w.rest_begin; t < w.rest_end; t += 0.1) {
    const Kinematics k = traj.Evaluate(t);
    EXPECT_EQ(k.v_world.norm(), 0.0) << t;
    EXPECT_EQ(k.a_world.norm(), 0.0) << t;
    EXPECT_EQ(k.omega_body.norm(), 0.0) << t;
    EXPECT_EQ(k.alpha_body.norm(), 0.0) << t;
    EXPECT_TRUE(traj.Pose(t).isApprox(rest, 0.0)) << t;
    EXPECT_NEAR(traj.Distance(t), 50.0, 1e-9) << t;
  }
  EXPECT_GT(traj.Evaluate(w.decel_begin + 0.5).v_world.norm(), 0.5);
  EXPECT_GT(traj.Evaluate(w.accel_end - 0.5).v_world.norm(), 0.5);
}

// At rest the IMU reads the reaction to gravity plus its bias and noise, and nothing else.
TEST(TrajectoryStops, ImuReadsGravityBiasAndNoiseAtRest) {
  const Trajectory traj(WithStop(50.0, 10.0), TerrainParams(), 5);
  const StopWindow w = traj.StopWindows()[0];
  ImuModelParams exact_model = Bmi088();
  exact_model.noise = false;
  const ImuSimulator exact(exact_model, Eigen::Isometry3d::Identity(), 3);
  ImuSimulator imu(Bmi088(), Eigen::Isometry3d::Identity(), 3);
  Eigen::Vector3d acc_sum = Eigen::Vector3d::Zero(), gyro_sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (double t = w.rest_begin; t < w.rest_end; t += 1.0 / imu.params().rate, ++n) {
    const Kinematics k = traj.Evaluate(t);
    const Eigen::Vector3d f = k.q_world_body.conjugate() * Eigen::Vector3d(0, 0, kGravity);
    const ImuSample s = exact.Exact(k);
    EXPECT_LT((s.acc - f).norm(), 1e-12) << t;
    EXPECT_EQ(s.gyro.norm(), 0.0) << t;
    const ImuSample m = imu.Measure(k);
    acc_sum += m.acc - f;
    gyro_sum += m.gyro;
  }
  ASSERT_GT(n, 1000);
  // Means of white noise over n samples: well within 5 sigma of the bias.
  const double acc_sigma = imu.params().acc_noise * std::sqrt(imu.params().rate / n);
  const double gyro_sigma = imu.params().gyro_noise * std::sqrt(imu.params().rate / n);
  EXPECT_LT((acc_sum / n - imu.initial_bias_acc()).norm(), 5 * acc_sigma + 1e-3);
  EXPECT_LT((gyro_sum / n - imu.initial_bias_gyro()).norm(), 5 * gyro_sigma + 1e-4);
}

// Speed and acceleration are continuous through the stop (the ramps are C2 in distance),
// and the horizontal acceleration stays within what the stop-free profile already has:
// the start's ramp peak plus the cruise variation's.
TEST(TrajectoryStops, SmoothRampsWithinTheProfilesLimits) {
  const TrajectoryParams p = WithStop(50.0, 10.0);
  const Trajectory traj(p, TerrainParams(), 5);
  const StopWindow w = traj.StopWindows()[0];
  const double vc = p.cruise_speed;
  const double limit =
      1.875 * vc / p.accel_duration + vc * p.speed_variation * kPi / p.speed_period;
  const double dt = 1e-3;
  Kinematics previous = traj.Evaluate(w.decel_begin - 1.0);
  double peak = 0.0, worst_dv = 0.0, worst_da = 0.0;
  for (double t = w.decel_begin - 1.0 + dt; t < w.accel_end + 1.0; t += dt) {
    const Kinematics k = traj.Evaluate(t);
    const Eigen::Vector2d a = k.a_world.head<2>();
    peak = std::max(peak, a.norm());
    worst_dv = std::max(worst_dv, (k.v_world - previous.v_world).head<2>().norm());
    worst_da = std::max(worst_da, (a - previous.a_world.head<2>()).norm());
    previous = k;
  }
  EXPECT_LT(peak, limit + 0.01);
  EXPECT_GT(peak, 0.9 * 1.875 * vc / p.accel_duration);  // a real ramp, not a creep
  EXPECT_LT(worst_dv, limit * dt * 1.01);
  EXPECT_LT(worst_da, 1e-3);  // jerk below 1 m/s^3: no step in acceleration
}

// Before the stop the trajectory is the stop-free one exactly; after it, the same path
// shifted by the stop's duration plus one ramp.
TEST(TrajectoryStops, SamePathShiftedAfterTheStop) {
  const Trajectory plain(LongLoop(), TerrainParams(), 5);
  const Trajectory stopped(WithStop(50.0, 10.0), TerrainParams(), 5);
  const StopWindow w = stopped.StopWindows()[0];
  for (double t = 0.0; t < w.decel_begin; t += 0.37) {
    EXPECT_TRUE(stopped.Pose(t).isApprox(plain.Pose(t), 0.0)) << t;
  }
  const double shift = 4.0 + 10.0;
  for (double t = w.accel_end; t < w.accel_end + 60.0; t += 0.37) {
    EXPECT_NEAR(stopped.Distance(t), plain.Distance(t - shift), 1e-9) << t;
    const Eigen::Vector3d a = stopped.Pose(t).translation(),
                          b = plain.Pose(t - shift).translation();
    EXPECT_LT((a - b).head<2>().norm(), 1e-9) << t;
  }
}

TEST(TrajectoryStops, TwoStopsInPathOrder) {
  TrajectoryParams p = WithStop(40.0, 5.0);
  p.stops.push_back({90.0, 3.0});
  const Trajectory traj(p, TerrainParams(), 5);
  const std::vector<StopWindow> windows = traj.StopWindows();
  ASSERT_EQ(windows.size(), 2u);
  EXPECT_GT(windows[1].decel_begin, windows[0].accel_end);
  EXPECT_NEAR(traj.Distance(0.5 * (windows[0].rest_begin + windows[0].rest_end)), 40.0, 1e-9);
  EXPECT_NEAR(traj.Distance(0.5 * (windows[1].rest_begin + windows[1].rest_end)), 90.0, 1e-9);
}

std::string ErrorOf(const TrajectoryParams& p) {
  try {
    const Trajectory t(p, TerrainParams(), 1);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryStops, RefusesStopsThePathCannotHold) {
  const double length = Trajectory(LongLoop(), TerrainParams(), 1).path_length();
  EXPECT_NE(ErrorOf(WithStop(length + 1.0, 5.0)).find("past the end"), std::string::npos);
  EXPECT_NE(ErrorOf(WithStop(1.0, 5.0)).find("too early"), std::string::npos);
  EXPECT_NE(ErrorOf(WithStop(50.0, 0.0)).find("duration"), std::string::npos);
  TrajectoryParams overlapping = WithStop(50.0, 5.0);
  overlapping.stops.push_back({52.0, 5.0});
  EXPECT_NE(ErrorOf(overlapping).find("overlaps stops[0]"), std::string::npos);
  TrajectoryParams reversed = WithStop(90.0, 5.0);
  reversed.stops.push_back({40.0, 5.0});
  EXPECT_NE(ErrorOf(reversed).find("stops[1]"), std::string::npos);
}

// The scene loader reads stops and names the file, the trajectory and the stop on error.
TEST(TrajectoryStops, SceneFileErrorsNameFileAndKey) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(EALIO_BINARY_DIR) / "test_sim_out" / "stops";
  fs::create_directories(dir);
  const std::string file = (dir / "s.yaml").string();
  const std::string head =
      "name: t\nbounds: [-20, -20, 140, 20]\nground: {resolution: 1.0}\ntrajectories:\n"
      "  a:\n    waypoints: [[0, 0], [60, 0], [120, 0], [120, 10], [0, 10]]\n";
  auto load = [&](const std::string& stops) {
    std::ofstream(file) << head << "    stops: " << stops << "\n";
    return LoadSceneFile(file);
  };
  const SceneSpec ok = load("[{at: 50, duration: 10}]");
  ASSERT_EQ(ok.trajectories.at("a").stops.size(), 1u);
  EXPECT_EQ(ok.trajectories.at("a").stops[0].at, 50.0);
  EXPECT_EQ(ok.trajectories.at("a").stops[0].duration, 10.0);
  auto expect_error = [&](const std::string& stops, const std::string& needle) {
    try {
      load(stops);
      FAIL() << "expected an error for " << stops;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file), std::string::npos) << what;
      EXPECT_NE(what.find("trajectories.a"), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  expect_error("[{at: 500, duration: 10}]", "stops[0].at (500 m) is past the end");
  expect_error("[{at: 50, duration: 10}, {at: 51, duration: 2}]", "stops[1]");
  expect_error("[{at: 50, duration: 10, speed: 2}]", "stops[0].speed");
  expect_error("[{at: 50}]", "stops[0].duration");
}

}  // namespace
}  // namespace ealio::sim
