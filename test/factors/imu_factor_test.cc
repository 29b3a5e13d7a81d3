// The IMU preintegration factor: zero residual on exact data, agreement with core's
// Preintegration::Residual, Jacobians of all four blocks (five with the gravity tilt), bad
// input.
#include "factors/imu_factor.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "factor_test_utils.h"
#include "factors/pose_manifold.h"
#include "imu_test_motion.h"

namespace ealio::factors {
namespace {

using Eigen::Vector3d;
using testing::CheckJacobians;
using testing::Motion;
using testing::PoseBlock;
using testing::RandomVector;
using testing::SpeedBiasBlock;

Vector15d Evaluate(const ImuFactor& f, const NavState& i, const NavState& j) {
  const std::vector<double> a = PoseBlock(i), b = SpeedBiasBlock(i), c = PoseBlock(j),
                            d = SpeedBiasBlock(j);
  const double* params[] = {a.data(), b.data(), c.data(), d.data()};
  Vector15d r;
  EXPECT_TRUE(f.Evaluate(params, r.data(), nullptr));
  return r;
}

class ImuFactorTest : public ::testing::Test {
 protected:
  Preintegration Integrate(const Vector3d& ba_lin, const Vector3d& bg_lin) const {
    std::vector<ImuSample> samples;
    for (int k = 0; k <= 1000; ++k) {
      samples.push_back(motion_.Imu(t0_ + k * (t1_ - t0_) / 1000.0, noise_.gravity, ba_, bg_));
    }
    Preintegration pre(ba_lin, bg_lin, noise_);
    pre.IntegrateSamples(samples, t0_, t1_);
    return pre;
  }

  Motion motion_;
  ImuNoiseParams noise_;
  const double t0_ = 0.3, t1_ = 0.8;
  const Vector3d ba_{0.02, -0.01, 0.03}, bg_{0.001, 0.002, -0.003};
};

TEST_F(ImuFactorTest, ZeroResidualOnExactDataFromTheTrueStates) {
  const Preintegration pre = Integrate(ba_, bg_);
  const NavState si = motion_.State(t0_, ba_, bg_), sj = motion_.State(t1_, ba_, bg_);
  const Vector15d raw = pre.Residual(si, sj);
  EXPECT_LT(raw.segment<3>(kPreP).norm(), 1e-6);
  EXPECT_LT(raw.segment<3>(kPreR).norm(), 1e-6);
  EXPECT_LT(raw.segment<3>(kPreV).norm(), 1e-6);
  const ImuFactor factor(pre);
  const Vector15d e = Evaluate(factor, si, sj);
  EXPECT_LT((e - factor.sqrt_information() * raw).norm(), 1e-9 * (1.0 + e.norm()));
  // Far below one standard deviation of the preintegration noise.
  EXPECT_LT(e.norm(), 0.05);
}

TEST_F(ImuFactorTest, FirstOrderBiasCorrectionKeepsTheResidualSmall) {
  const Vector3d dba(2e-3, -1e-3, 1e-3), dbg(2e-4, -1e-4, 3e-4);
  const Preintegration pre = Integrate(ba_ + dba, bg_ + dbg);  // linearised at wrong biases
  const NavState si = motion_.State(t0_, ba_, bg_), sj = motion_.State(t1_, ba_, bg_);
  const ImuFactor factor(pre);
  const Vector15d corrected = factor.sqrt_information().inverse() * Evaluate(factor, si, sj);
  const NavState si_lin = motion_.State(t0_, ba_ + dba, bg_ + dbg);
  // At its own linearisation biases no correction applies: the deltas miss the true motion.
  const Vector15d uncorrected = pre.Residual(si_lin, sj);
  EXPECT_LT(corrected.head<9>().norm(), 1e-6);
  EXPECT_GT(uncorrected.head<9>().norm(), 100.0 * corrected.head<9>().norm());
}

TEST_F(ImuFactorTest, ReproducesPreintegrationResidualAtRandomStates) {
  std::mt19937 rng(5);
  const Preintegration pre = Integrate(ba_, bg_);
  const ImuFactor factor(pre);
  for (int trial = 0; trial < 100; ++trial) {
    NavState si =
        motion_.State(t0_, ba_ + RandomVector(&rng, 0.05), bg_ + RandomVector(&rng, 0.01));
    NavState sj =
        motion_.State(t1_, ba_ + RandomVector(&rng, 0.05), bg_ + RandomVector(&rng, 0.01));
    si.p_world_imu += RandomVector(&rng, 1.0);
    sj.q_world_imu = sj.q_world_imu * so3::ExpQuat(RandomVector(&rng, 0.5));
    sj.v_world += RandomVector(&rng, 1.0);
    const Vector15d expected = factor.sqrt_information() * pre.Residual(si, sj);
    EXPECT_LT((Evaluate(factor, si, sj) - expected).norm(), 1e-9 * expected.norm());
  }
}

TEST_F(ImuFactorTest, JacobiansMatchNumericForEveryBlock) {
  std::mt19937 rng(9);
  const PoseManifold pose_manifold;
  for (int trial = 0; trial < 100; ++trial) {
    // Linearisation biases and states both off the truth, so every term is exercised.
    const Preintegration pre =
        Integrate(ba_ + RandomVector(&rng, 0.05), bg_ + RandomVector(&rng, 0.01));
    const ImuFactor factor(pre);
    NavState si =
        motion_.State(t0_, ba_ + RandomVector(&rng, 0.05), bg_ + RandomVector(&rng, 0.01));
    NavState sj =
        motion_.State(t1_, ba_ + RandomVector(&rng, 0.05), bg_ + RandomVector(&rng, 0.01));
    si.q_world_imu = si.q_world_imu * so3::ExpQuat(RandomVector(&rng, 0.3));
    sj.p_world_imu += RandomVector(&rng, 0.5);
    const auto report =
        CheckJacobians(factor, {&pose_manifold, nullptr, &pose_manifold, nullptr},
                       {PoseBlock(si), SpeedBiasBlock(si), PoseBlock(sj), SpeedBiasBlock(sj)});
    ASSERT_TRUE(report.evaluated);
    EXPECT_LT(report.max_relative_error, 1e-6) << "trial " << trial << "\n" << report.log;
  }
}

// With the gravity tilt as a fifth block: at zero tilt the factor is the fixed-gravity one;
// a tilt changes only the position and velocity residuals; every Jacobian, the tilt's
// included, matches the numeric one.
TEST_F(ImuFactorTest, GravityTiltBlockAgreesAtZeroAndHasExactJacobians) {
  const Preintegration pre = Integrate(ba_, bg_);
  const ImuFactor fixed(pre);
  const ImuFactor tilted(pre, {}, ImuFactor::Gravity::kEstimated);
  EXPECT_FALSE(fixed.estimates_gravity());
  ASSERT_TRUE(tilted.estimates_gravity());
  ASSERT_EQ(tilted.parameter_block_sizes().size(), 5u);
  EXPECT_EQ(tilted.parameter_block_sizes()[4], kGravityTiltSize);
  const NavState si = motion_.State(t0_, ba_, bg_), sj = motion_.State(t1_, ba_, bg_);
  const std::vector<double> a = PoseBlock(si), b = SpeedBiasBlock(si), c = PoseBlock(sj),
                            d = SpeedBiasBlock(sj), zero = {0.0, 0.0}, tilt = {0.01, -0.02};
  const double* at_zero[] = {a.data(), b.data(), c.data(), d.data(), zero.data()};
  const double* at_tilt[] = {a.data(), b.data(), c.data(), d.data(), tilt.data()};
  Vector15d r0, r1;
  ASSERT_TRUE(tilted.Evaluate(at_zero, r0.data(), nullptr));
  ASSERT_TRUE(tilted.Evaluate(at_tilt, r1.data(), nullptr));
  EXPECT_LT((r0 - Evaluate(fixed, si, sj)).norm(), 1e-12);
  const Vector15d raw = fixed.sqrt_information().inverse() * (r1 - r0);
  EXPECT_GT(raw.segment<3>(kPreV).norm(), 1e-3);  // 0.022 rad of 9.8 m/s^2 over 0.5 s
  EXPECT_LT(raw.segment<3>(kPreR).norm(), 1e-9);
  EXPECT_LT(raw.tail<6>().norm(), 1e-9);

  std::mt19937 rng(13);
  const PoseManifold pose_manifold;
  for (int trial = 0; trial < 50; ++trial) {
    NavState i = motion_.State(t0_, ba_ + RandomVector(&rng, 0.05), bg_ + RandomVector(&rng, 0.01));
    NavState j = motion_.State(t1_, ba_ + RandomVector(&rng, 0.05), bg_ + RandomVector(&rng, 0.01));
    i.q_world_imu = i.q_world_imu * so3::ExpQuat(RandomVector(&rng, 0.3));
    const Vector3d t = RandomVector(&rng, 0.05);
    const auto report = CheckJacobians(
        tilted, {&pose_manifold, nullptr, &pose_manifold, nullptr, nullptr},
        {PoseBlock(i), SpeedBiasBlock(i), PoseBlock(j), SpeedBiasBlock(j), {t.x(), t.y()}});
    ASSERT_TRUE(report.evaluated);
    EXPECT_LT(report.max_relative_error, 1e-6) << "trial " << trial << "\n" << report.log;
  }
}

TEST(TiltedGravity, KeepsTheMagnitudeAndTiltsAboutTheGivenAxes) {
  const double g = 9.80665;
  EXPECT_EQ(TiltedGravity(Eigen::Vector2d::Zero(), g), GravityVector(g));
  const Vector3d about_y = TiltedGravity(Eigen::Vector2d(0.0, 0.1), g);
  EXPECT_NEAR(about_y.norm(), g, 1e-12);
  EXPECT_NEAR(about_y.x(), -g * std::sin(0.1), 1e-12);  // Exp(0.1 y) (0, 0, -g)
  EXPECT_NEAR(about_y.y(), 0.0, 1e-12);
  // The Jacobian against central differences.
  const Eigen::Vector2d theta(0.03, -0.07);
  const Eigen::Matrix<double, 3, 2> J = TiltedGravityJacobian(theta, g);
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d h = Eigen::Vector2d::Zero();
    h[k] = 1e-6;
    const Vector3d numeric = (TiltedGravity(theta + h, g) - TiltedGravity(theta - h, g)) / 2e-6;
    EXPECT_LT((J.col(k) - numeric).norm(), 1e-7) << "column " << k;
  }
}

TEST_F(ImuFactorTest, RejectsAnEmptyInterval) {
  const Preintegration empty(ba_, bg_, noise_);
  EXPECT_THROW(ImuFactor{empty}, std::invalid_argument);
}

TEST_F(ImuFactorTest, RejectsZeroNoise) {
  ImuNoiseParams zero{0.0, 0.0, 0.0, 0.0, 9.80665};
  Preintegration pre(ba_, bg_, zero);
  pre.IntegrateMeasurement(0.01, Vector3d(0, 0, 9.8), Vector3d::Zero());
  EXPECT_THROW(ImuFactor{pre}, std::invalid_argument);
}

TEST_F(ImuFactorTest, GuardsANearSingularCovariance) {
  noise_.acc_bias_walk = 0.0;  // bias blocks of the covariance are exactly zero
  noise_.gyro_bias_walk = 0.0;
  const Preintegration pre = Integrate(ba_, bg_);
  const ImuFactor factor(pre);
  EXPECT_TRUE(factor.sqrt_information().allFinite());
  const Vector15d e = Evaluate(factor, motion_.State(t0_, ba_, bg_), motion_.State(t1_, ba_, bg_));
  EXPECT_TRUE(e.allFinite());
}

}  // namespace
}  // namespace ealio::factors
