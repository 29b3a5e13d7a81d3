#include "factors/pose_prior_factor.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "factor_test_utils.h"
#include "factors/pose_manifold.h"

namespace ealio::factors {
namespace {

TEST(PosePriorFactor, ResidualIsZeroAtThePriorAndScalesWithSigma) {
  const Eigen::Vector3d p0(1, 2, 3);
  const Eigen::Quaterniond q0 = so3::ExpQuat(Eigen::Vector3d(0.1, -0.2, 0.3));
  const PosePriorFactor f(p0, q0, 0.02, 0.01);
  double pose[kPoseSize];
  SetPose(p0, q0, pose);
  const double* params[] = {pose};
  double r[6];
  ASSERT_TRUE(f.Evaluate(params, r, nullptr));
  for (double x : r) EXPECT_NEAR(x, 0.0, 1e-12);

  // 4 cm along y and 0.02 rad about the body's z: 2 sigmas each.
  SetPose(p0 + Eigen::Vector3d(0, 0.04, 0), q0 * so3::ExpQuat(Eigen::Vector3d(0, 0, 0.02)), pose);
  ASSERT_TRUE(f.Evaluate(params, r, nullptr));
  EXPECT_NEAR(r[kPos + 1], 2.0, 1e-9);
  EXPECT_NEAR(r[kRot + 2], 2.0, 1e-9);
  EXPECT_NEAR(r[kPos] + r[kPos + 2] + r[kRot] + r[kRot + 1], 0.0, 1e-9);
}

TEST(PosePriorFactor, JacobianMatchesNumeric) {
  std::mt19937 rng(11);
  const PoseManifold manifold;
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<double> prior = testing::RandomPose(&rng);
    const PosePriorFactor f(PosePosition(prior.data()), PoseRotation(prior.data()), 0.05, 0.02);
    // Near the prior (the solver's use) and far from it (rotations up to 3 rad away).
    const std::vector<double> x = trial % 2 == 0 ? testing::RandomPose(&rng) : [&] {
      std::vector<double> near(kPoseSize);
      SetPose(PosePosition(prior.data()) + testing::RandomVector(&rng, 0.1),
              PoseRotation(prior.data()) * so3::ExpQuat(testing::RandomVector(&rng, 0.1)),
              near.data());
      return near;
    }();
    const auto report = testing::CheckJacobians(f, {&manifold}, {x});
    ASSERT_TRUE(report.evaluated) << report.log;
    EXPECT_LT(report.max_relative_error, 1e-6) << report.log;
  }
}

TEST(PosePriorFactor, RejectsBadSigmas) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  EXPECT_THROW(PosePriorFactor(Eigen::Vector3d::Zero(), q, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(PosePriorFactor(Eigen::Vector3d::Zero(), q, 0.1, std::nan("")),
               std::invalid_argument);
}

}  // namespace
}  // namespace ealio::factors
