#include "eval/dead_reckoning.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "eval/eval_error.h"
#include "sim/imu_model.h"
#include "sim/trajectory.h"

namespace ealio::eval {
namespace {

const Eigen::Vector3d kGravity(0.0, 0.0, -9.80665);

// A robot standing still with identity attitude: poses every second from 0 to `seconds`.
std::vector<StampedPose> StandingStill(int seconds) {
  std::vector<StampedPose> poses(seconds + 1);
  for (int k = 0; k <= seconds; ++k) {
    poses[k].time = k;
    poses[k].p = Eigen::Vector3d(1.0, 2.0, 3.0);
  }
  return poses;
}

// 100 Hz samples of an IMU standing still with the bias `bias(t)`.
template <typename Bias>
std::vector<ImuSample> StillImu(int seconds, Bias bias) {
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 100 * seconds; ++k) {
    ImuSample s;
    s.time = 0.01 * k;
    s.acc = -kGravity + bias(s.time);
    samples.push_back(s);
  }
  return samples;
}

void ExpectRaises(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& ref,
                  const DeadReckoningParams& params, EvalErrorCode code) {
  try {
    DeadReckon(imu, ref, params);
    ADD_FAILURE() << "no error for code " << ToString(code);
  } catch (const EvalError& e) {
    EXPECT_EQ(e.code(), code) << e.what();
  }
}

// Exact samples of a simulated drive: the bound has nothing to lose but the integration
// rule's error and the attitude slerped between reference poses.
TEST(DeadReckoning, ExactImuReproducesASimulatedDrive) {
  sim::TrajectoryParams tp;
  tp.waypoints = {{0, 0}, {12, -1}, {18, 6}, {10, 14}, {-2, 10}};
  const sim::Trajectory traj(tp, sim::TerrainParams(), 3);
  sim::ImuModelParams model = sim::Bmi088();
  model.noise = false;
  const sim::ImuSimulator imu_sim(model, Eigen::Isometry3d::Identity(), 1);
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 200 * 40; ++k) imu.push_back(imu_sim.Exact(traj.Evaluate(k / 200.0)));
  std::vector<StampedPose> ref;
  for (int k = 0; k <= 100 * 40; ++k) {
    const sim::Kinematics state = traj.Evaluate(k / 100.0);
    ref.push_back({state.time, state.q_world_body, state.p_world});
  }
  const std::vector<StampedPose> track = DeadReckon(imu, ref, DeadReckoningParams());
  ASSERT_EQ(track.size(), ref.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    EXPECT_EQ(track[k].time, ref[k].time);
    EXPECT_TRUE(track[k].q.isApprox(ref[k].q));
    worst = std::max(worst, (track[k].p - ref[k].p).norm());
  }
  EXPECT_LT(worst, 0.01);  // m over 40 s and 60-odd m of driving
}

// A bias the bound is not told of is a constant acceleration: x = b t^2 / 2, exactly, since
// the trapezoidal rule integrates a constant without error.
TEST(DeadReckoning, UnknownBiasDriftsAsHalfBTSquared) {
  const Eigen::Vector3d b(0.02, -0.01, 0.005);
  const std::vector<StampedPose> track =
      DeadReckon(StillImu(10, [&](double) { return b; }), StandingStill(10), {});
  ASSERT_EQ(track.size(), 11u);
  for (const StampedPose& pose : track) {
    const Eigen::Vector3d expected = Eigen::Vector3d(1, 2, 3) + 0.5 * b * pose.time * pose.time;
    EXPECT_LT((pose.p - expected).norm(), 1e-9) << pose.time;
  }
}

TEST(DeadReckoning, KnownLinearBiasLeavesNoDrift) {
  const Eigen::Vector3d b0(0.02, -0.01, 0.005), b1(-0.03, 0.04, 0.0);
  DeadReckoningParams params;
  params.bias_acc_start = b0;
  params.bias_acc_end = b1;
  const std::vector<StampedPose> track =
      DeadReckon(StillImu(10, [&](double t) { return Eigen::Vector3d(b0 + t / 10.0 * (b1 - b0)); }),
                 StandingStill(10), params);
  for (const StampedPose& pose : track) {
    EXPECT_LT((pose.p - Eigen::Vector3d(1, 2, 3)).norm(), 1e-9) << pose.time;
  }
}

// Standing still, a static start tells the bias exactly; a start too short for any sample
// is an error, not a zero bias.
TEST(DeadReckoning, StaticStartGivesTheBias) {
  const Eigen::Vector3d b(0.02, -0.01, 0.005);
  DeadReckoningParams params;
  params.static_bias_seconds = 3.0;
  const std::vector<StampedPose> track =
      DeadReckon(StillImu(10, [&](double) { return b; }), StandingStill(10), params);
  for (const StampedPose& pose : track) {
    EXPECT_LT((pose.p - Eigen::Vector3d(1, 2, 3)).norm(), 1e-9) << pose.time;
  }
  std::vector<ImuSample> late = StillImu(10, [&](double) { return b; });
  late.erase(late.begin(), late.begin() + 50);  // starts at 0.5 s
  params.static_bias_seconds = 0.25;
  ExpectRaises(late, StandingStill(10), params, EvalErrorCode::kBadParameter);
}

TEST(DeadReckoning, AxisDeadReckonsOneDirectionAndKeepsTheOthers) {
  const Eigen::Vector3d b(0.02, -0.01, 0.005);
  DeadReckoningParams params;
  params.axis = Eigen::Vector3d(3.0, 0.0, 0.0);  // not unit: the direction is what counts
  const std::vector<StampedPose> track =
      DeadReckon(StillImu(10, [&](double) { return b; }), StandingStill(10), params);
  for (const StampedPose& pose : track) {
    EXPECT_NEAR(pose.p.x(), 1.0 + 0.5 * b.x() * pose.time * pose.time, 1e-9);
    EXPECT_EQ(pose.p.y(), 2.0);
    EXPECT_EQ(pose.p.z(), 3.0);
  }
}

TEST(DeadReckoning, OnlyTheReferencePosesTheImuCoversAreWritten) {
  std::vector<ImuSample> imu = StillImu(10, [](double) { return Eigen::Vector3d::Zero(); });
  imu.erase(imu.begin(), imu.begin() + 250);  // starts at 2.5 s
  const std::vector<StampedPose> track = DeadReckon(imu, StandingStill(10), {});
  ASSERT_EQ(track.size(), 8u);  // 3 s ... 10 s: the last IMU sample is at 10 s
  EXPECT_EQ(track.front().time, 3.0);
  EXPECT_EQ(track.back().time, 10.0);
}

TEST(DeadReckoning, BadInputRaisesNamedErrors) {
  const std::vector<StampedPose> ref = StandingStill(10);
  const std::vector<ImuSample> imu = StillImu(10, [](double) { return Eigen::Vector3d::Zero(); });
  ExpectRaises({}, ref, {}, EvalErrorCode::kEmptyTrajectory);
  ExpectRaises(imu, {ref.front()}, {}, EvalErrorCode::kEmptyTrajectory);
  std::vector<ImuSample> backwards = imu;
  backwards[500].time = 1.0;
  ExpectRaises(backwards, ref, {}, EvalErrorCode::kBadTimestamps);
  std::vector<StampedPose> later = ref;
  for (StampedPose& pose : later) pose.time += 100.0;
  ExpectRaises(imu, later, {}, EvalErrorCode::kBadParameter);
  std::vector<StampedPose> nan_pose = ref;
  nan_pose[3].p.y() = std::nan("");
  ExpectRaises(imu, nan_pose, {}, EvalErrorCode::kBadPose);
  DeadReckoningParams zero_axis;
  zero_axis.axis = Eigen::Vector3d::Zero();
  ExpectRaises(imu, ref, zero_axis, EvalErrorCode::kBadParameter);
  DeadReckoningParams nan_bias;
  nan_bias.bias_acc_start.x() = std::nan("");
  ExpectRaises(imu, ref, nan_bias, EvalErrorCode::kBadParameter);
  DeadReckoningParams negative_static;
  negative_static.static_bias_seconds = -1.0;
  ExpectRaises(imu, ref, negative_static, EvalErrorCode::kBadParameter);
}

}  // namespace
}  // namespace ealio::eval
