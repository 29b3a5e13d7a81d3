#include "eval/ape.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/so3.h"
#include "eval/eval_error.h"
#include "eval/evaluate.h"
#include "io/trajectory.h"
#include "test_util.h"

namespace ealio::eval {
namespace {

using testing::Loop;

const std::string kData = std::string(EALIO_SOURCE_DIR) + "/test/data/eval/";

TEST(Ape, TrajectoryAgainstItselfIsZero) {
  const auto traj = Loop(100);
  for (const AlignMode mode :
       {AlignMode::kNone, AlignMode::kOrigin, AlignMode::kSe3, AlignMode::kSim3}) {
    EvalParams params;
    params.align = mode;
    const EvalResult r = Evaluate(traj, traj, params);
    EXPECT_LT(r.ape.trans.max, 1e-9) << ToString(mode);
    EXPECT_LT(r.ape.rot_deg.max, 1e-6) << ToString(mode);
    EXPECT_EQ(r.ape.trans.count, 100u);
  }
}

TEST(Ape, PureOffsetGivesItsNormWithoutAlignmentAndZeroWithSe3) {
  // Closed form: every pose is off by the same d, so every error is |d| and std is 0.
  const auto ref = Loop(60);
  auto est = ref;
  const Eigen::Vector3d d(0.3, -0.4, 1.2);  // |d| = 1.3
  for (auto& p : est) p.p += d;
  const ApeResult r = ComputeApe(est, ref);
  EXPECT_NEAR(r.trans.rmse, 1.3, 1e-12);
  EXPECT_NEAR(r.trans.mean, 1.3, 1e-12);
  EXPECT_NEAR(r.trans.max, 1.3, 1e-12);
  EXPECT_NEAR(r.trans.std, 0.0, 1e-12);
  EXPECT_LT(r.rot_deg.max, 1e-9);
  EvalParams se3;
  EXPECT_LT(Evaluate(est, ref, se3).ape.trans.max, 1e-9);
}

TEST(Ape, RotationErrorIsTheRelativeAngleInDegrees) {
  const Eigen::Quaterniond a = so3::ExpQuat(Eigen::Vector3d(0.3, 0.2, -0.1));
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  for (const double deg : {0.001, 1.0, 45.0, 179.0}) {
    const Eigen::Quaterniond b = a * so3::ExpQuat(axis * deg * M_PI / 180.0);
    EXPECT_NEAR(RotationAngleDeg(a, b), deg, 1e-9) << deg;
    EXPECT_NEAR(RotationAngleDeg(a, Eigen::Quaterniond(-b.coeffs())), deg, 1e-9) << "sign " << deg;
  }
}

// test/data/eval: ref.tum is 6 poses at 1 m along x with identity attitude, est.tum misses
// the last pose, has poses 2 and 3 4 ms late / 3 ms early, position offsets
//   (0.3, 0.4, 0) (0, 0.1, 0) (0, 0, -0.2) (0, 0, 0) (1.2, 0.5, 0)
// and yaw errors 0, 1, 2, 0, 10 deg. Without alignment:
//   trans e = {0.5, 0.1, 0.2, 0, 1.3}: mean 2.1/5 = 0.42, sse 1.99, rmse sqrt(0.398),
//     median 0.2, std sqrt(0.398 - 0.42^2) = sqrt(0.2216), min 0, max 1.3;
//   rot e = {0, 1, 2, 0, 10}: mean 2.6, rmse sqrt(105/5) = sqrt(21), median 1,
//     std sqrt(21 - 2.6^2) = sqrt(14.24), min 0, max 10.
TEST(Ape, FixedReferencePairMatchesHandComputedStatistics) {
  const auto est = io::ReadTum(kData + "est.tum");
  const auto ref = io::ReadTum(kData + "ref.tum");
  EvalParams params;
  params.align = AlignMode::kNone;
  params.compute_rpe = false;
  const EvalResult r = Evaluate(est, ref, params);
  ASSERT_EQ(r.association.est.size(), 5u);
  const ErrorStats& t = r.ape.trans;
  EXPECT_NEAR(t.mean, 0.42, 1e-9);
  EXPECT_NEAR(t.rmse, std::sqrt(0.398), 1e-9);
  EXPECT_NEAR(t.median, 0.2, 1e-9);
  EXPECT_NEAR(t.std, std::sqrt(0.2216), 1e-9);
  EXPECT_NEAR(t.min, 0.0, 1e-9);
  EXPECT_NEAR(t.max, 1.3, 1e-9);
  const ErrorStats& q = r.ape.rot_deg;
  EXPECT_NEAR(q.mean, 2.6, 1e-9);
  EXPECT_NEAR(q.rmse, std::sqrt(21.0), 1e-9);
  EXPECT_NEAR(q.median, 1.0, 1e-9);
  EXPECT_NEAR(q.std, std::sqrt(14.24), 1e-9);
  EXPECT_NEAR(q.max, 10.0, 1e-9);
}

TEST(Ape, AlignmentsAreOptimalInTheirClass) {
  const auto ref = Loop(120);
  auto est = ref;
  for (std::size_t k = 0; k < est.size(); ++k) {
    const double s = static_cast<double>(k);
    est[k].p = 1.02 * est[k].p + Eigen::Vector3d(0.3 * std::sin(0.7 * s), 0.1 * std::cos(s), 1.0);
  }
  EvalParams none, se3, sim3;
  none.align = AlignMode::kNone;
  sim3.align = AlignMode::kSim3;
  // se3 is least squares among rigid maps (identity is one), sim3 among similarities.
  const double r_none = Evaluate(est, ref, none).ape.trans.rmse;
  const double r_se3 = Evaluate(est, ref, se3).ape.trans.rmse;
  const double r_sim3 = Evaluate(est, ref, sim3).ape.trans.rmse;
  EXPECT_LT(r_se3, r_none);
  EXPECT_LT(r_sim3, r_se3);
}

TEST(Ape, Se3OnTheCollinearFixedPairIsDegenerate) {
  // ref.tum is a straight line: the rotation about it is not determined (evo refuses too).
  EvalParams params;
  try {
    Evaluate(io::ReadTum(kData + "est.tum"), io::ReadTum(kData + "ref.tum"), params);
    FAIL() << "expected EvalError";
  } catch (const EvalError& e) {
    EXPECT_EQ(e.code(), EvalErrorCode::kDegenerate);
  }
}

TEST(Ape, ExtrinsicMapsEstimateIntoGroundTruthFrame) {
  // The ground truth is of a frame mounted at T_imu_gt on the body; an estimate of the IMU
  // frame mapped by that extrinsic must match it exactly, and be off without it.
  const auto est_imu = Loop(80);
  Eigen::Isometry3d T_imu_gt = Eigen::Isometry3d::Identity();
  T_imu_gt.linear() = so3::Exp(Eigen::Vector3d(0.0, 0.0, 0.5));
  T_imu_gt.translation() = Eigen::Vector3d(0.1, -0.2, 0.4);
  auto ref_gt = est_imu;
  for (auto& p : ref_gt) {
    const Eigen::Isometry3d T = Eigen::Translation3d(p.p) * p.q * T_imu_gt;
    p.p = T.translation();
    p.q = Eigen::Quaterniond(T.rotation());
  }
  EvalParams params;
  params.align = AlignMode::kNone;
  EXPECT_GT(Evaluate(est_imu, ref_gt, params).ape.trans.max, 0.1);
  params.T_est_ref = T_imu_gt;
  const EvalResult r = Evaluate(est_imu, ref_gt, params);
  EXPECT_LT(r.ape.trans.max, 1e-9);
  EXPECT_LT(r.ape.rot_deg.max, 1e-6);
}

TEST(Ape, RejectsUnequalOrEmptyInput) {
  const auto traj = Loop(5);
  EXPECT_THROW(ComputeApe(traj, Loop(4)), EvalError);
  EXPECT_THROW(ComputeApe({}, {}), EvalError);
}

}  // namespace
}  // namespace ealio::eval
