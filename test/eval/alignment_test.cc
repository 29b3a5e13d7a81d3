#include "eval/alignment.h"

#include <gtest/gtest.h>

#include "core/so3.h"
#include "eval/eval_error.h"
#include "test_util.h"

namespace ealio::eval {
namespace {

using testing::Loop;

// Applies x -> s R x + t to a trajectory directly (an independent path from ApplyAlignment).
std::vector<StampedPose> Transform(const std::vector<StampedPose>& traj, const Eigen::Matrix3d& R,
                                   const Eigen::Vector3d& t, double s) {
  std::vector<StampedPose> out = traj;
  for (auto& pose : out) {
    pose.p = s * R * pose.p + t;
    pose.q = Eigen::Quaterniond(R * pose.q.toRotationMatrix());
  }
  return out;
}

class AlignmentRecovery : public ::testing::TestWithParam<AlignMode> {};

TEST_P(AlignmentRecovery, RecoversAKnownTransform) {
  const AlignMode mode = GetParam();
  const auto ref = Loop(200);
  const Eigen::Matrix3d R = so3::Exp(Eigen::Vector3d(0.4, -1.1, 2.5));
  const Eigen::Vector3d t(12.0, -7.5, 3.25);
  const double s = mode == AlignMode::kSim3 ? 0.83 : 1.0;
  // est = inverse transform of ref, so the alignment est -> ref must be (s, R, t).
  const auto est = Transform(ref, R.transpose(), -R.transpose() * t / s, 1.0 / s);
  const Sim3 T = ComputeAlignment(est, ref, mode);
  EXPECT_LT((T.R - R).norm(), 1e-9);
  EXPECT_LT((T.t - t).norm(), 1e-9);
  EXPECT_NEAR(T.s, s, 1e-9);
  const auto aligned = ApplyAlignment(T, est);
  for (std::size_t k = 0; k < ref.size(); ++k) {
    ASSERT_LT((aligned[k].p - ref[k].p).norm(), 1e-9) << k;
    ASSERT_LT(aligned[k].q.angularDistance(ref[k].q), 1e-9) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, AlignmentRecovery,
                         ::testing::Values(AlignMode::kSe3, AlignMode::kSim3, AlignMode::kOrigin),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(Umeyama, ReturnsARotationForMirroredPoints) {
  // dst is a mirror image of src: the best orthogonal map is a reflection; the fix must
  // return a proper rotation instead.
  Eigen::Matrix3Xd src(3, 5);
  src << 0, 1, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 0, 1, 1;
  Eigen::Matrix3Xd dst = src;
  dst.row(2) *= -1.0;
  const Sim3 T = Umeyama(src, dst, false);
  EXPECT_NEAR(T.R.determinant(), 1.0, 1e-12);
  EXPECT_LT((T.R * T.R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Umeyama, Sim3MatchesClosedFormForPureScale) {
  // dst = 2 src (a scaling about the origin): s = 2, R = I, t = 0.
  Eigen::Matrix3Xd src(3, 4);
  src << 1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1;
  const Sim3 T = Umeyama(src, 2.0 * src, true);
  EXPECT_NEAR(T.s, 2.0, 1e-12);
  EXPECT_LT((T.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT((T.t).norm(), 1e-12);
}

TEST(Umeyama, RejectsDegenerateInput) {
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 1, 2, 3, 0, 2, 4, 6, 0, 0, 0, 0;
  EXPECT_THROW(Umeyama(line, line, false), EvalError);
  Eigen::Matrix3Xd two(3, 2);
  two << 0, 1, 0, 1, 0, 1;
  EXPECT_THROW(Umeyama(two, two, true), EvalError);
  EXPECT_THROW(Umeyama(Eigen::Matrix3Xd::Random(3, 5), Eigen::Matrix3Xd::Random(3, 6), false),
               EvalError);
}

TEST(Alignment, NoneIsIdentityAndOriginMatchesFirstPose) {
  const auto ref = Loop(20);
  auto est = Loop(20);
  for (std::size_t k = 0; k < est.size(); ++k) est[k].p.x() += 0.01 * k;  // drift
  const Sim3 none = ComputeAlignment(est, ref, AlignMode::kNone);
  EXPECT_EQ(none.R, Eigen::Matrix3d::Identity());
  EXPECT_EQ(none.t, Eigen::Vector3d::Zero());
  EXPECT_EQ(none.s, 1.0);
  const auto moved = Transform(est, so3::Exp(Eigen::Vector3d(0, 0, 1.0)), {5, 5, 5}, 1.0);
  const auto aligned = ApplyAlignment(ComputeAlignment(moved, ref, AlignMode::kOrigin), moved);
  EXPECT_LT((aligned[0].p - ref[0].p).norm(), 1e-12);
  EXPECT_LT(aligned[0].q.angularDistance(ref[0].q), 1e-12);
  // The drift is kept (origin alignment does not spread it over the trajectory).
  EXPECT_NEAR((aligned.back().p - ref.back().p).norm(), 0.1 * 1.9, 1e-9);
}

TEST(Alignment, ParsesModeNames) {
  for (const AlignMode m :
       {AlignMode::kNone, AlignMode::kOrigin, AlignMode::kSe3, AlignMode::kSim3}) {
    EXPECT_EQ(ParseAlignMode(ToString(m)), m);
  }
  EXPECT_THROW(ParseAlignMode("SE3x"), EvalError);
  EXPECT_THROW(ComputeAlignment({}, {}, AlignMode::kSe3), EvalError);
}

}  // namespace
}  // namespace ealio::eval
