#include "factors/bias_hold_factor.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "factor_test_utils.h"

namespace ealio::factors {
namespace {

TEST(BiasHoldFactor, ResidualIsTheBiasChangeAlongEachDirection) {
  const BiasHoldFactor f({Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, 0, 1)},
                         Eigen::Vector3d(0.1, 0.2, 0.3), 0.01);
  // Velocity and gyroscope bias are not held; the accelerometer bias moved by (0.01, 5, -0.02).
  const double sb[kSpeedBiasSize] = {7, 8, 9, 0.11, 5.2, 0.28, 4, 5, 6};
  const double* params[] = {sb};
  double r[2];
  ASSERT_TRUE(f.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 1.0, 1e-9);   // along x (the direction is normalised)
  EXPECT_NEAR(r[1], -2.0, 1e-9);  // along z; the change along y is free
  EXPECT_EQ(f.num_residuals(), 2);
}

TEST(BiasHoldFactor, JacobianMatchesNumeric) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const BiasHoldFactor f({testing::RandomVector(&rng, 1.0), testing::RandomVector(&rng, 1.0)},
                           testing::RandomVector(&rng, 0.1), 0.002);
    std::vector<double> sb(kSpeedBiasSize);
    for (double& x : sb) x = testing::RandomVector(&rng, 1.0).x();
    const auto report = testing::CheckJacobians(f, {nullptr}, {sb});
    ASSERT_TRUE(report.evaluated) << report.log;
    EXPECT_LT(report.max_relative_error, 1e-8) << report.log;
  }
}

// A residual that pulls the whole accelerometer bias towards (1, 1, 1), as weak LiDAR terms
// pull it through the velocity: e = (b_a - target) / sigma.
struct PullTowards {
  template <typename T>
  bool operator()(const T* sb, T* e) const {
    for (int i = 0; i < 3; ++i) e[i] = (sb[3 + i] - T(1.0)) / T(0.1);
    return true;
  }
};

TEST(BiasHoldFactor, HoldsTheBiasAlongItsDirectionOnly) {
  double sb[kSpeedBiasSize] = {0};
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<PullTowards, 3, kSpeedBiasSize>(new PullTowards), nullptr,
      sb);
  problem.AddResidualBlock(
      new BiasHoldFactor({Eigen::Vector3d::UnitX()}, Eigen::Vector3d::Zero(), 1e-4), nullptr, sb);
  ceres::Solver::Options options;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable());
  EXPECT_NEAR(sb[3], 0.0, 1e-5);  // held along x: (0.1 / 1e-4)^-2 of the pull gets through
  EXPECT_NEAR(sb[4], 1.0, 1e-3);  // free along y and z
  EXPECT_NEAR(sb[5], 1.0, 1e-3);
}

TEST(BiasHoldFactor, RejectsBadInput) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  EXPECT_THROW(BiasHoldFactor({}, Eigen::Vector3d::Zero(), 0.01), std::invalid_argument);
  EXPECT_THROW(BiasHoldFactor({x, x, x, x}, Eigen::Vector3d::Zero(), 0.01), std::invalid_argument);
  EXPECT_THROW(BiasHoldFactor({Eigen::Vector3d::Zero()}, Eigen::Vector3d::Zero(), 0.01),
               std::invalid_argument);
  EXPECT_THROW(BiasHoldFactor({x}, Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(BiasHoldFactor({x}, Eigen::Vector3d::Constant(std::nan("")), 0.01),
               std::invalid_argument);
}

}  // namespace
}  // namespace ealio::factors
