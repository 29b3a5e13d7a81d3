#include "eval/rpe.h"

#include <gtest/gtest.h>

#include "core/so3.h"
#include "eval/alignment.h"
#include "eval/eval_error.h"
#include "eval/evaluate.h"
#include "test_util.h"

namespace ealio::eval {
namespace {

using testing::Line;
using testing::Loop;

TEST(RpePairs, ConsecutivePairsStartWhereThePathFirstReachesDelta) {
  // 1 m per pose, delta 3 m: the path reaches 3 m at pose 3, then 6, 9, ... (as evo).
  RpeParams params;
  params.delta = 3.0;
  const IndexPairs pairs = SelectPairsByPath(Line(20), params);
  const IndexPairs expected = {{3, 6}, {6, 9}, {9, 12}, {12, 15}, {15, 18}};
  EXPECT_EQ(pairs, expected);
}

TEST(RpePairs, AllPairsTakeEveryStartWithinTolerance) {
  RpeParams params;
  params.delta = 3.0;
  params.all_pairs = true;
  const IndexPairs pairs = SelectPairsByPath(Line(20), params);
  ASSERT_EQ(pairs.size(), 17u);  // i = 0..16; from 17 on, 3 m of path is not left
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_EQ(pairs[k].first, k);
    EXPECT_EQ(pairs[k].second, k + 3);
  }
}

TEST(RpePairs, AllPairsPicksNearestAndRespectsTolerance) {
  // Steps of 0.4 m: path lengths from pose 0 are 0, 0.4, ..., so delta 1.0 is nearest at
  // 0.8 and 1.2 about equally; evo's argmin keeps the first (0.8, index 2). A 10 % tolerance
  // (0.1 m) rejects both; a 25 % one accepts.
  std::vector<StampedPose> poses = Line(6);
  for (auto& p : poses) p.p *= 0.4;
  RpeParams params;
  params.delta = 1.0;
  params.all_pairs = true;
  EXPECT_TRUE(SelectPairsByPath(poses, params).empty());
  params.rel_delta_tol = 0.25;
  const IndexPairs pairs = SelectPairsByPath(poses, params);
  ASSERT_FALSE(pairs.empty());
  EXPECT_EQ(pairs.front(), (std::pair<std::size_t, std::size_t>(0, 2)));
}

TEST(Rpe, ConstantScaleErrorGivesKnownRelativeError) {
  // est = 1.01 ref on a straight line; pairs 10 m apart on the reference path have a
  // relative error of exactly 0.01 * 10 = 0.1 m each and no rotation error.
  const auto ref = Line(101);
  auto est = ref;
  for (auto& p : est) p.p *= 1.01;
  RpeParams params;
  params.delta = 10.0;
  params.pairs_from_reference = true;
  const RpeResult r = ComputeRpe(est, ref, params);
  EXPECT_EQ(r.pairs.size(), 9u);  // marks at 10, 20, ..., 100
  EXPECT_NEAR(r.trans.rmse, 0.1, 1e-9);
  EXPECT_NEAR(r.trans.mean, 0.1, 1e-9);
  EXPECT_NEAR(r.trans.max, 0.1, 1e-9);
  EXPECT_NEAR(r.trans.std, 0.0, 1e-9);
  EXPECT_NEAR(r.rot_deg.max, 0.0, 1e-9);
}

TEST(Rpe, PairsFollowTheEstimatedPathByDefault) {
  // est = 1.25 ref: 10 m of estimated path is 8 poses (8 m of reference), error 0.25 * 8.
  const auto ref = Line(50);
  auto est = ref;
  for (auto& p : est) p.p *= 1.25;
  const RpeResult r = ComputeRpe(est, ref, RpeParams{});
  ASSERT_FALSE(r.pairs.empty());
  EXPECT_EQ(r.pairs.front(), (std::pair<std::size_t, std::size_t>(8, 16)));
  EXPECT_NEAR(r.trans.mean, 2.0, 1e-9);
}

TEST(Rpe, YawDriftGivesKnownRotationError) {
  const auto ref = Line(40);
  auto est = ref;
  const double rate_deg = 0.5;  // per pose
  for (std::size_t k = 0; k < est.size(); ++k) {
    est[k].q = so3::ExpQuat(Eigen::Vector3d(0, 0, k * rate_deg * M_PI / 180.0));
  }
  RpeParams params;
  params.delta = 5.0;
  params.pairs_from_reference = true;
  const RpeResult r = ComputeRpe(est, ref, params);
  EXPECT_NEAR(r.rot_deg.min, 5 * rate_deg, 1e-9);
  EXPECT_NEAR(r.rot_deg.max, 5 * rate_deg, 1e-9);
}

TEST(Rpe, InvariantToARigidMotionOfTheEstimate) {
  const auto ref = Loop(300);
  auto est = ref;
  for (std::size_t k = 0; k < est.size(); ++k) est[k].p += Eigen::Vector3d(0.001 * k, 0, 0);
  Sim3 T;
  T.R = so3::Exp(Eigen::Vector3d(0.3, 0.2, 1.0));
  T.t = Eigen::Vector3d(4, 5, 6);
  const RpeResult a = ComputeRpe(est, ref);
  const RpeResult b = ComputeRpe(ApplyAlignment(T, est), ref);
  ASSERT_EQ(a.pairs, b.pairs);
  EXPECT_NEAR(a.trans.rmse, b.trans.rmse, 1e-9);
  EXPECT_NEAR(a.rot_deg.rmse, b.rot_deg.rmse, 1e-9);
  EXPECT_GT(a.trans.rmse, 1e-4);
}

TEST(Rpe, RejectsBadDeltaAndReportsNoPairs) {
  const auto traj = Line(5);
  RpeParams params;
  params.delta = 0.0;
  EXPECT_THROW(SelectPairsByPath(traj, params), EvalError);
  params.delta = 100.0;
  try {
    ComputeRpe(traj, traj, params);
    FAIL() << "expected EvalError";
  } catch (const EvalError& e) {
    EXPECT_EQ(e.code(), EvalErrorCode::kNoRpePairs);
  }
  // In a whole evaluation a too long delta skips RPE instead of failing APE.
  EvalParams eval_params;
  eval_params.align = AlignMode::kNone;
  eval_params.rpe = params;
  const EvalResult r = Evaluate(traj, traj, eval_params);
  EXPECT_FALSE(r.has_rpe);
  EXPECT_NE(r.rpe_skipped.find("delta"), std::string::npos);
}

}  // namespace
}  // namespace ealio::eval
