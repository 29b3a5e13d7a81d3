#include "eval/frames.h"

#include <gtest/gtest.h>

#include "core/so3.h"
#include "eval/eval_error.h"

namespace ealio::eval {
namespace {

TEST(Frames, BodyTransformComposesOnTheRight) {
  StampedPose pose;
  pose.time = 3.0;
  pose.p = Eigen::Vector3d(1, 2, 3);
  pose.q = so3::ExpQuat(Eigen::Vector3d(0, 0, M_PI / 2));  // yaw 90 deg
  Eigen::Isometry3d T_est_ref = Eigen::Isometry3d::Identity();
  T_est_ref.translation() = Eigen::Vector3d(1, 0, 0);  // 1 m ahead of the IMU
  const StampedPose out = ApplyBodyTransform({pose}, T_est_ref).at(0);
  // Ahead in the body is +y in the world after the yaw: (1, 2, 3) + (0, 1, 0).
  EXPECT_LT((out.p - Eigen::Vector3d(1, 3, 3)).norm(), 1e-12);
  EXPECT_LT(out.q.angularDistance(pose.q), 1e-12);
  EXPECT_EQ(out.time, 3.0);
}

TEST(Frames, ParsesExtrinsicText) {
  const Eigen::Isometry3d T =
      ParseExtrinsic("0.1 -0.2 0.3 0 0 0.7071067811865476 0.7071067811865476");
  EXPECT_LT((T.translation() - Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 1e-15);
  EXPECT_LT((T.linear() - so3::Exp(Eigen::Vector3d(0, 0, M_PI / 2))).norm(), 1e-12);
  const Eigen::Isometry3d C = ParseExtrinsic("1,2,3, 0,0,0,1");
  EXPECT_LT((C.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
}

TEST(Frames, RejectsMalformedExtrinsic) {
  for (const char* bad : {"", "1 2 3", "1 2 3 0 0 0 1 5", "1 2 x 0 0 0 1", "1 2 3 0 0 0 2",
                          "1 2 3 0 0 0 nan", "1 2 3e 0 0 0 1"}) {
    try {
      ParseExtrinsic(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const EvalError& e) {
      EXPECT_EQ(e.code(), EvalErrorCode::kBadParameter) << bad;
    }
  }
}

}  // namespace
}  // namespace ealio::eval
