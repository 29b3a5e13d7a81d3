#include "factors/pose_manifold.h"

#include <random>

#include <ceres/manifold_test_utils.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "factor_test_utils.h"

namespace ealio::factors {
namespace {

using ceres::Vector;

Vector RandomPoseVector(std::mt19937* rng) {
  const std::vector<double> p = testing::RandomPose(rng);
  return Eigen::Map<const Vector>(p.data(), 7);
}

Vector RandomTangent(std::mt19937* rng, double scale) {
  Vector d(6);
  d << testing::RandomVector(rng, scale), testing::RandomVector(rng, 0.5 * scale);
  return d;
}

// Every invariant of EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD except HasCorrectPlusJacobianAt and
// HasCorrectMinusJacobianAt, which do not hold by design (see pose_manifold.h).
TEST(PoseManifoldTest, ManifoldInvariantsHold) {
  std::mt19937 rng(1);
  const PoseManifold manifold;
  constexpr double kTolerance = 1e-9;
  for (int trial = 0; trial < 100; ++trial) {
    const Vector x = RandomPoseVector(&rng);
    const Vector delta = RandomTangent(&rng, 1.0);
    // A quaternion and its negative are one rotation; Minus takes the short way round, so
    // Plus(x, Minus(y, x)) returns y up to that sign. y is drawn in the sign Plus produces.
    Vector y(7);
    manifold.Plus(x.data(), RandomTangent(&rng, 1.5).data(), y.data());
    const Vector zero_tangent = Vector::Zero(6);
    EXPECT_THAT(manifold, ceres::XPlusZeroIsXAt(x, kTolerance));
    EXPECT_THAT(manifold, ceres::XMinusXIsZeroAt(x, kTolerance));
    EXPECT_THAT(manifold, ceres::MinusPlusIsIdentityAt(x, delta, kTolerance));
    EXPECT_THAT(manifold, ceres::MinusPlusIsIdentityAt(x, zero_tangent, kTolerance));
    EXPECT_THAT(manifold, ceres::PlusMinusIsIdentityAt(x, x, kTolerance));
    EXPECT_THAT(manifold, ceres::PlusMinusIsIdentityAt(x, y, kTolerance));
    EXPECT_THAT(manifold, ceres::MinusPlusJacobianIsIdentityAt(x, kTolerance));
    EXPECT_THAT(manifold, ceres::HasCorrectRightMultiplyByPlusJacobianAt(x, kTolerance));
  }
}

TEST(PoseManifoldTest, PlusIsRightPerturbationTranslationFirst) {
  std::mt19937 rng(2);
  const PoseManifold manifold;
  const Vector x = RandomPoseVector(&rng);
  Vector delta(6);
  delta << 0.1, -0.2, 0.3, 0.01, 0.02, -0.03;
  Vector y(7);
  ASSERT_TRUE(manifold.Plus(x.data(), delta.data(), y.data()));
  EXPECT_LT((PosePosition(y.data()) - PosePosition(x.data()) - delta.head<3>()).norm(), 1e-15);
  const Eigen::Matrix3d expected =
      PoseRotation(x.data()).toRotationMatrix() * so3::Exp(delta.tail<3>());
  EXPECT_LT((PoseRotation(y.data()).toRotationMatrix() - expected).norm(), 1e-12);
}

TEST(PoseManifoldTest, JacobiansAreTheTangentConvention) {
  std::mt19937 rng(3);
  const PoseManifold manifold;
  const Vector x = RandomPoseVector(&rng);
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> M;
  ASSERT_TRUE(manifold.PlusJacobian(x.data(), P.data()));
  ASSERT_TRUE(manifold.MinusJacobian(x.data(), M.data()));
  Eigen::Matrix<double, 7, 6> expected = Eigen::Matrix<double, 7, 6>::Zero();
  expected.topRows<6>().setIdentity();
  EXPECT_TRUE(P.isApprox(expected, 0.0) && P == expected);
  EXPECT_TRUE(M == expected.transpose());
}

TEST(PoseManifoldTest, MinusTangentJacobianMatchesNumeric) {
  std::mt19937 rng(4);
  const PoseManifold manifold;
  for (int trial = 0; trial < 100; ++trial) {
    const Vector x0 = RandomPoseVector(&rng);
    Vector y(7);
    manifold.Plus(x0.data(), RandomTangent(&rng, 1.0).data(), y.data());
    const Eigen::Matrix<double, 6, 6> J = PoseManifold::MinusTangentJacobian(y.data(), x0.data());
    Eigen::Matrix<double, 6, 6> Jn;
    constexpr double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Vector e = Vector::Zero(6), yp(7), ym(7), dp(6), dm(6);
      e[i] = h;
      manifold.Plus(y.data(), e.data(), yp.data());
      manifold.Plus(y.data(), (-e).eval().data(), ym.data());
      manifold.Minus(yp.data(), x0.data(), dp.data());
      manifold.Minus(ym.data(), x0.data(), dm.data());
      Jn.col(i) = (dp - dm) / (2 * h);
    }
    EXPECT_LT((J - Jn).norm(), 1e-7);
  }
}

}  // namespace
}  // namespace ealio::factors
