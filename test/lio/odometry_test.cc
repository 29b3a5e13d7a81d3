#include "lio/odometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "eval/evaluate.h"
#include "sim_fixture.h"

namespace ealio::lio {
namespace {

using testing::RunOdometry;
using testing::ShortDemoSequence;
using testing::SimConfig;
using testing::Trajectory;

double ApeRmse(const std::vector<Estimate>& estimates) {
  eval::EvalParams params;
  params.align = eval::AlignMode::kOrigin;
  params.compute_rpe = false;
  return eval::Evaluate(Trajectory(estimates), ShortDemoSequence().ground_truth, params)
      .ape.trans.rmse;
}

class OdometryModes : public ::testing::TestWithParam<Mode> {};

// Every mode tracks the short demo: one estimate per scan after initialisation, LiDAR used
// after the bootstrap, and an APE well below the demo's bound of 0.10 m.
TEST_P(OdometryModes, TracksTheShortDemoSequence) {
  Config config = SimConfig();
  ApplyMode(GetParam(), &config.odometry);
  const auto& seq = ShortDemoSequence();
  const std::vector<Estimate> estimates = RunOdometry(seq.output.bag, config);
  // 7 s at 10 Hz less the 1 s initialisation window.
  EXPECT_GE(estimates.size(), 55u);
  EXPECT_LE(estimates.size(), 70u);
  int lidar_used = 0;
  for (const Estimate& e : estimates) {
    lidar_used += e.lidar_used;
    // The LiDAR's correction of the IMU's prediction: millimetres a scan while tracking, none
    // where the IMU alone carried the scan.
    if (e.lidar_used) {
      EXPECT_GT(e.correction, 0.0) << e.time;
      EXPECT_LT(e.correction, 0.03) << e.time;
    } else {
      EXPECT_EQ(e.correction, 0.0) << e.time;
    }
  }
  // The five scans that build the first map come from the IMU alone (register_start_scans).
  EXPECT_GE(lidar_used, static_cast<int>(estimates.size()) - 5);
  EXPECT_LT(ApeRmse(estimates), 0.10);
  if (GetParam() == Mode::kBaseline) {
    for (const Estimate& e : estimates) EXPECT_EQ(e.angle, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(AllModes, OdometryModes,
                         ::testing::Values(Mode::kBaseline, Mode::kAngle, Mode::kFull),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(Odometry, IsDeterministic) {
  const Config config = SimConfig();
  const auto a = RunOdometry(ShortDemoSequence().output.bag, config);
  const auto b = RunOdometry(ShortDemoSequence().output.bag, config);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].time, b[i].time);
    EXPECT_EQ(a[i].state.p_world_imu, b[i].state.p_world_imu);
    EXPECT_EQ(a[i].state.q_world_imu.coeffs(), b[i].state.q_world_imu.coeffs());
  }
}

// Threads share the scan's work in chunks that do not depend on their count: 1, 2 and 4 threads
// give the same bits, in every mode.
TEST(Odometry, TrajectoryIsIdenticalForAnyThreadCount) {
  for (Mode mode : {Mode::kBaseline, Mode::kFull}) {
    Config config = SimConfig();
    ApplyMode(mode, &config.odometry);
    config.odometry.threads = 1;
    const auto reference = RunOdometry(ShortDemoSequence().output.bag, config);
    for (int threads : {2, 4}) {
      config.odometry.threads = threads;
      const auto run = RunOdometry(ShortDemoSequence().output.bag, config);
      ASSERT_EQ(run.size(), reference.size()) << threads;
      for (size_t i = 0; i < run.size(); ++i) {
        EXPECT_EQ(run[i].state.p_world_imu, reference[i].state.p_world_imu) << threads << " " << i;
        EXPECT_EQ(run[i].state.q_world_imu.coeffs(), reference[i].state.q_world_imu.coeffs());
        EXPECT_EQ(run[i].state.v_world, reference[i].state.v_world);
        EXPECT_EQ(run[i].degeneracy.assessment.s_deg, reference[i].degeneracy.assessment.s_deg);
        EXPECT_EQ(run[i].map_voxels, reference[i].map_voxels);
        EXPECT_EQ(run[i].gicp, reference[i].gicp);
        EXPECT_EQ(run[i].point_to_plane, reference[i].point_to_plane);
        EXPECT_EQ(run[i].angle, reference[i].angle);
      }
    }
  }
}

// Keeping the targets of points that moved less than the re-association distance, and
// stopping the rounds once the solve moves no point that far, tracks as a fresh search in
// every round does (0: the reference); a negative distance is refused.
TEST(Odometry, ReassociationKeepsTheTrackOfAFullSearch) {
  Config reference = SimConfig();
  reference.odometry.estimator.reassociation_distance = 0.0;
  const Config config = SimConfig();
  ASSERT_GT(config.odometry.estimator.reassociation_distance, 0.0);
  const auto a = RunOdometry(ShortDemoSequence().output.bag, reference);
  const auto b = RunOdometry(ShortDemoSequence().output.bag, config);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  int iterations_a = 0, iterations_b = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, (a[i].state.p_world_imu - b[i].state.p_world_imu).norm());
    iterations_a += a[i].solver_iterations;
    iterations_b += b[i].solver_iterations;
  }
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(iterations_b, iterations_a);  // fewer rounds were needed
  Config bad = SimConfig();
  bad.odometry.estimator.reassociation_distance = -0.1;
  EXPECT_THROW(Odometry{bad.odometry}, std::invalid_argument);
}

class OdometryWindows : public ::testing::TestWithParam<int> {};

// N = 1 and N > 1 both track, and marginalisation keeps the window (so the solve) at N states.
TEST_P(OdometryWindows, TrackWithAConstantWindow) {
  Config config = SimConfig();
  config.odometry.estimator.window_size = GetParam();
  Odometry odometry(config.odometry);
  std::vector<Estimate> estimates;
  int max_states = 0;
  odometry.SetCallback([&](const Estimate& e) {
    estimates.push_back(e);
    max_states = std::max(max_states, odometry.window_states());
  });
  testing::FeedBag(ShortDemoSequence().output.bag, config, &odometry);
  EXPECT_GE(estimates.size(), 55u);
  EXPECT_EQ(max_states, GetParam());
  EXPECT_LT(ApeRmse(estimates), 0.10);
}

INSTANTIATE_TEST_SUITE_P(Sizes, OdometryWindows, ::testing::Values(1, 3));

TEST(Odometry, FullModeReportsDegeneracyAndMapChanges) {
  const auto estimates = RunOdometry(ShortDemoSequence().output.bag, SimConfig());
  int assessed = 0, inserted = 0;
  for (const Estimate& e : estimates) {
    if (!e.has_degeneracy) continue;
    ++assessed;
    inserted += e.inserted;
    const auto& a = e.degeneracy.assessment;
    EXPECT_GE(a.s_deg, 0.0);
    EXPECT_LE(a.s_deg, 1.0);
    EXPECT_GE(a.translation.kappa, 1.0);
    EXPECT_EQ(e.inserted, !e.degeneracy.gated);
  }
  EXPECT_GE(assessed, 50);
  EXPECT_GT(inserted, 0);
}

// The scans that build the first map come from the IMU alone unless register_start_scans:
// registered against a map of one to four scans they would only pick up its tilt. The map gate
// still judges them, at their predicted pose, when assess_start_scans says so.
TEST(Odometry, StartScansFromTheImuAloneAreStillAssessed) {
  Config config = SimConfig();
  config.odometry.estimator.register_start_scans = false;
  config.odometry.estimator.assess_start_scans = true;
  const auto estimates = RunOdometry(ShortDemoSequence().output.bag, config);
  ASSERT_GE(estimates.size(), 10u);
  EXPECT_FALSE(estimates[0].has_degeneracy);  // nothing to match: the map is empty
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_FALSE(estimates[i].lidar_used) << i;
    EXPECT_TRUE(estimates[i].warnings.empty()) << i;
    if (i > 0) {
      EXPECT_TRUE(estimates[i].has_degeneracy) << i;
    }
  }
  EXPECT_TRUE(estimates[5].lidar_used);
  EXPECT_LT(ApeRmse(estimates), 0.10);
  config.odometry.estimator.assess_start_scans = false;
  const auto unassessed = RunOdometry(ShortDemoSequence().output.bag, config);
  for (size_t i = 0; i < 5; ++i) EXPECT_FALSE(unassessed[i].has_degeneracy) << i;
  config.odometry.estimator.register_start_scans = true;
  EXPECT_TRUE(RunOdometry(ShortDemoSequence().output.bag, config)[1].lidar_used);
}

// With a gate no scan passes, the paper's policy freezes the map after the bootstrap, while
// kUnmapped lets the gated scans map new space and adds nothing to a voxel the map holds (a
// hash collision still replaces its bucket's voxel, as for every scan).
TEST(Odometry, UnmappedPolicyGrowsTheMapWithoutTouchingItsVoxels) {
  Config config = SimConfig();
  config.odometry.map_update.tau_global = 1.0;
  config.odometry.max_consecutive_gated = 0;
  config.odometry.map_update.policy = degeneracy::GatePolicy::kPaper;
  Config unmapped = config;
  unmapped.odometry.map_update.policy = degeneracy::GatePolicy::kUnmapped;
  int created_paper = 0, created_unmapped = 0, gated = 0;
  for (const Estimate& e : RunOdometry(ShortDemoSequence().output.bag, config)) {
    if (e.has_degeneracy) created_paper += e.degeneracy.voxels_created;
  }
  for (const Estimate& e : RunOdometry(ShortDemoSequence().output.bag, unmapped)) {
    if (!e.has_degeneracy) continue;
    gated += e.degeneracy.gated;
    created_unmapped += e.degeneracy.voxels_created;
    EXPECT_EQ(e.degeneracy.voxels_updated, 0);
  }
  EXPECT_GE(gated, 50);
  EXPECT_EQ(created_paper, 0);
  EXPECT_GT(created_unmapped, 100);
}

// Estimating the gravity's tilt keeps its magnitude, moves it off the still start's vertical
// by a fraction of a degree (the horizontal accelerometer bias over g is ~0.35 deg here), and
// still tracks; off, the world's gravity stays (0, 0, -g) exactly.
TEST(Odometry, EstimatedGravityKeepsItsMagnitudeAndTracks) {
  Config config = SimConfig();
  config.odometry.estimator.estimate_gravity = false;
  const double g = config.odometry.imu.gravity;
  for (const Estimate& e : RunOdometry(ShortDemoSequence().output.bag, config)) {
    EXPECT_EQ(e.gravity_world, GravityVector(g));
  }
  config.odometry.estimator.estimate_gravity = true;
  const std::vector<Estimate> estimates = RunOdometry(ShortDemoSequence().output.bag, config);
  ASSERT_GE(estimates.size(), 55u);
  double max_tilt = 0.0;
  for (const Estimate& e : estimates) {
    EXPECT_NEAR(e.gravity_world.norm(), g, 1e-9);
    max_tilt = std::max(max_tilt, std::acos(-e.gravity_world.z() / g));
  }
  EXPECT_GT(max_tilt, 1e-5);
  EXPECT_LT(max_tilt, 2.0 * M_PI / 180.0);
  EXPECT_LT(ApeRmse(estimates), 0.10);
}

TEST(Odometry, DropsOutOfOrderMeasurementsWithAWarning) {
  Odometry odometry(SimConfig().odometry);
  odometry.AddImu({1.0, Eigen::Vector3d(0, 0, 9.8), Eigen::Vector3d::Zero()});
  odometry.AddImu({0.5, Eigen::Vector3d(0, 0, 9.8), Eigen::Vector3d::Zero()});
  odometry.AddImu({1.1, Eigen::Vector3d(NAN, 0, 9.8), Eigen::Vector3d::Zero()});
  LidarScan scan;
  scan.time_begin = 0.9;
  scan.time_end = 1.0;
  odometry.AddScan(scan);
  odometry.AddScan(scan);  // the same time again
  const auto warnings = odometry.TakeWarnings();
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_NE(warnings[0].find("did not increase"), std::string::npos);
  EXPECT_NE(warnings[1].find("non-finite"), std::string::npos);
  EXPECT_NE(warnings[2].find("scan time did not increase"), std::string::npos);
}

}  // namespace
}  // namespace ealio::lio
