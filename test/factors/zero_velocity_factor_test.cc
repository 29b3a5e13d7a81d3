#include "factors/zero_velocity_factor.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "factor_test_utils.h"

namespace ealio::factors {
namespace {

TEST(ZeroVelocityFactor, ResidualIsVelocityOverSigma) {
  const ZeroVelocityFactor f(0.01);
  const double sb[kSpeedBiasSize] = {0.02, -0.01, 0.005, 1, 2, 3, 4, 5, 6};
  const double* params[] = {sb};
  double r[3];
  ASSERT_TRUE(f.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[0], 2.0, 1e-12);
  EXPECT_NEAR(r[1], -1.0, 1e-12);
  EXPECT_NEAR(r[2], 0.5, 1e-12);
}

TEST(ZeroVelocityFactor, JacobianMatchesNumeric) {
  std::mt19937 rng(3);
  const ZeroVelocityFactor f(0.005);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> sb(kSpeedBiasSize);
    for (double& x : sb) x = testing::RandomVector(&rng, 1.0).x();
    const auto report = testing::CheckJacobians(f, {nullptr}, {sb});
    ASSERT_TRUE(report.evaluated) << report.log;
    EXPECT_LT(report.max_relative_error, 1e-8) << report.log;
  }
}

TEST(ZeroVelocityFactor, RejectsBadSigma) {
  EXPECT_THROW(ZeroVelocityFactor(0.0), std::invalid_argument);
  EXPECT_THROW(ZeroVelocityFactor(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace ealio::factors
