#include "eval/association.h"

#include <limits>

#include <gtest/gtest.h>

#include "eval/eval_error.h"
#include "test_util.h"

namespace ealio::eval {
namespace {

using testing::Loop;

EvalErrorCode CodeOf(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref,
                     const AssociationParams& params = {}) {
  try {
    Associate(est, ref, params);
  } catch (const EvalError& e) {
    return e.code();
  }
  ADD_FAILURE() << "expected EvalError";
  return EvalErrorCode::kWriteFailed;
}

TEST(Association, IdenticalStampsMatchOneToOne) {
  const auto traj = Loop(50);
  const Association a = Associate(traj, traj);
  ASSERT_EQ(a.est.size(), 50u);
  for (std::size_t k = 0; k < 50; ++k) {
    EXPECT_EQ(a.est_index[k], k);
    EXPECT_EQ(a.ref_index[k], k);
  }
  EXPECT_EQ(a.max_abs_dt, 0.0);
}

TEST(Association, DropsMissingStampsOnEitherSide) {
  const auto ref = Loop(100);
  std::vector<StampedPose> est;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    if (k % 7 != 3) est.push_back(ref[k]);  // estimate misses every 7th pose
  }
  std::vector<StampedPose> ref_gappy;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    if (k < 40 || k >= 50) ref_gappy.push_back(ref[k]);  // reference misses 10 in a row
  }
  const Association a = Associate(est, ref_gappy);
  std::size_t expected = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) expected += (k % 7 != 3) && (k < 40 || k >= 50);
  ASSERT_EQ(a.est.size(), expected);
  for (std::size_t k = 0; k < a.est.size(); ++k) EXPECT_EQ(a.est[k].time, a.ref[k].time);
}

TEST(Association, MatchesJitterWithinToleranceOnly) {
  const auto ref = Loop(40);
  auto est = ref;
  for (std::size_t k = 0; k < est.size(); ++k) {
    est[k].time += (k % 2 ? 1.0 : -1.0) * 0.004 * static_cast<double>(k % 3);  // 0, 4, 8 ms
  }
  est[10].time = ref[10].time + 0.02;  // 20 ms off: no partner within 10 ms
  const Association a = Associate(est, ref);
  EXPECT_EQ(a.est.size(), 39u);
  for (std::size_t k = 0; k < a.est.size(); ++k) {
    EXPECT_EQ(a.est_index[k], a.ref_index[k]);
    EXPECT_NE(a.est_index[k], 10u);
  }
  EXPECT_NEAR(a.max_abs_dt, 0.008, 1e-6);
  // A looser tolerance admits it.
  AssociationParams loose;
  loose.t_max_diff = 0.03;
  EXPECT_EQ(Associate(est, ref, loose).est.size(), 40u);
}

TEST(Association, ShorterTrajectoryIsMatchedAgainstDenseOne) {
  const auto ref = Loop(1000, 100.0);  // 100 Hz ground truth
  std::vector<StampedPose> est;
  for (std::size_t k = 0; k < ref.size(); k += 10) {
    est.push_back(ref[k]);
    est.back().time += 0.002;  // 10 Hz estimate, 2 ms late
  }
  const Association a = Associate(est, ref);
  ASSERT_EQ(a.est.size(), est.size());
  for (std::size_t k = 0; k < a.est.size(); ++k) EXPECT_EQ(a.ref_index[k], 10 * k);
  // And the other way round (estimate denser than reference).
  const Association b = Associate(ref, est);
  ASSERT_EQ(b.est.size(), est.size());
  for (std::size_t k = 0; k < b.est.size(); ++k) EXPECT_EQ(b.est_index[k], 10 * k);
}

TEST(Association, TimeOffsetIsAddedToTheEstimate) {
  const auto ref = Loop(30);
  auto est = ref;
  for (auto& p : est) p.time -= 0.55;  // estimate clock 0.55 s behind
  EXPECT_EQ(CodeOf(est, ref), EvalErrorCode::kNoMatches);
  AssociationParams params;
  params.t_offset = 0.55;
  const Association a = Associate(est, ref, params);
  ASSERT_EQ(a.est.size(), 30u);
  EXPECT_DOUBLE_EQ(a.est[3].time, ref[3].time - 0.55);  // keeps its own stamp
  EXPECT_EQ(a.ref_index[3], 3u);
}

TEST(Association, TieTakesTheEarlierStamp) {
  std::vector<StampedPose> ref(2), est(1);
  ref[0].time = 0.0;
  ref[1].time = 0.01;
  est[0].time = 0.005;
  AssociationParams params;
  params.t_max_diff = 0.006;
  EXPECT_EQ(Associate(est, ref, params).ref_index.at(0), 0u);
}

TEST(Association, RejectsBadInput) {
  const auto traj = Loop(10);
  EXPECT_EQ(CodeOf({}, traj), EvalErrorCode::kEmptyTrajectory);
  auto backwards = traj;
  std::swap(backwards[3].time, backwards[4].time);
  EXPECT_EQ(CodeOf(backwards, traj), EvalErrorCode::kBadTimestamps);
  auto duplicate = traj;
  duplicate[5].time = duplicate[4].time;
  EXPECT_EQ(CodeOf(traj, duplicate), EvalErrorCode::kBadTimestamps);
  auto nan_pose = traj;
  nan_pose[2].p.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CodeOf(nan_pose, traj), EvalErrorCode::kBadPose);
  AssociationParams negative;
  negative.t_max_diff = -0.01;
  EXPECT_EQ(CodeOf(traj, traj, negative), EvalErrorCode::kBadParameter);
  AssociationParams inf_offset;
  inf_offset.t_offset = std::numeric_limits<double>::infinity();
  EXPECT_EQ(CodeOf(traj, traj, inf_offset), EvalErrorCode::kBadParameter);
}

TEST(Association, NoOverlapNamesBothRanges) {
  const auto ref = Loop(10, 10.0, 100.0);
  const auto est = Loop(10, 10.0, 200.0);
  try {
    Associate(est, ref);
    FAIL() << "expected EvalError";
  } catch (const EvalError& e) {
    EXPECT_EQ(e.code(), EvalErrorCode::kNoMatches);
    EXPECT_NE(std::string(e.what()).find("t_max_diff"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("200.0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ealio::eval
