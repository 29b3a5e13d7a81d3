#include "core/so3.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace ealio::so3 {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(So3, HatIsCrossProductAndVeeInvertsIt) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_NEAR((Hat(a) * b - a.cross(b)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((Vee(Hat(a)) - a).norm(), 0.0, 1e-15);
}

TEST(So3, ExpIsARotation) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Matrix3d R = Exp(RandomUnit(rng) * 3.0 * (i + 1) / 100.0);
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
}

// Exp then Log returns the rotation vector, for random and for edge angles.
TEST(So3, ExpLogRoundTrip) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> angle(0.0, kPi - 1e-3);
  std::vector<double> angles = {0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 0.5, 2.0, kPi - 1e-6};
  for (int i = 0; i < 200; ++i) angles.push_back(angle(rng));
  for (double theta : angles) {
    const Eigen::Vector3d phi = RandomUnit(rng) * theta;
    const Eigen::Vector3d back = Log(Exp(phi));
    // Near pi, the accuracy is limited by the rotation matrix itself (sin(theta) ~ 1e-6).
    const double tol = theta > kPi - 1e-5 ? 1e-8 : 1e-12;
    EXPECT_NEAR((back - phi).norm(), 0.0, tol) << "theta = " << theta;
    EXPECT_NEAR((LogQuat(ExpQuat(phi)) - phi).norm(), 0.0, tol) << "theta = " << theta;
  }
}

TEST(So3, LogOfExactlyPiHasAngleLogPi) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d phi = Log(R);
  EXPECT_NEAR(phi.norm(), kPi, 1e-12);
  EXPECT_NEAR(std::abs(phi.normalized().y()), 1.0, 1e-12);
}

TEST(So3, LogQuatIgnoresQuaternionSign) {
  const Eigen::Quaterniond q = ExpQuat(Eigen::Vector3d(0.1, -0.2, 0.3));
  Eigen::Quaterniond neg = q;
  neg.coeffs() = -q.coeffs();
  EXPECT_NEAR((LogQuat(q) - LogQuat(neg)).norm(), 0.0, 1e-14);
}

// Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d): columns of Jr from central differences of
// Log(Exp(phi)^T Exp(phi + h e_k)) / h.
Eigen::Matrix3d NumericRightJacobian(const Eigen::Vector3d& phi) {
  const double h = 1e-6;
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
    const Eigen::Vector3d plus = Log(Exp(phi).transpose() * Exp(phi + e));
    const Eigen::Vector3d minus = Log(Exp(phi).transpose() * Exp(phi - e));
    J.col(k) = (plus - minus) / (2.0 * h);
  }
  return J;
}

TEST(So3, RightJacobianMatchesNumericDifferentiation) {
  std::mt19937_64 rng(3);
  for (double theta : {0.0, 1e-7, 1e-5, 1e-3, 0.1, 1.0, 2.5, 3.0}) {
    const Eigen::Vector3d phi = RandomUnit(rng) * theta;
    const Eigen::Matrix3d J = RightJacobian(phi);
    EXPECT_LT((J - NumericRightJacobian(phi)).norm(), 1e-8) << "theta = " << theta;
    EXPECT_LT((RightJacobianInverse(phi) * J - Eigen::Matrix3d::Identity()).norm(), 1e-10)
        << "theta = " << theta;
  }
}

TEST(So3, OrthonormalizeReturnsNearestRotation) {
  Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.4, 0.1, -0.3));
  Eigen::Matrix3d noisy = R;
  noisy(0, 1) += 1e-3;
  const Eigen::Matrix3d fixed = Orthonormalize(noisy);
  EXPECT_NEAR((fixed.transpose() * fixed - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
  EXPECT_LT((fixed - R).norm(), 1e-3);
}

}  // namespace
}  // namespace ealio::so3
