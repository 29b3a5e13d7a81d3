#include "lio/weak_directions.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace ealio::lio {
namespace {

WeakDirectionParams Enabled() {
  WeakDirectionParams p;
  p.enabled = true;
  return p;
}

Eigen::Matrix3d Rotated(const Eigen::Vector3d& eigenvalues, const Eigen::Matrix3d& R) {
  return R * eigenvalues.asDiagonal() * R.transpose();
}

TEST(WeakDirections, TunnelAxisIsWeak) {
  // Walls and floor: thousands of m^-2 across, a few along the axis (the rotated x).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto weak = WeakTranslationDirections(Rotated({2.0, 4000.0, 6000.0}, R), Enabled());
  ASSERT_EQ(weak.size(), 1u);
  EXPECT_NEAR(std::abs(weak[0].dot(R.col(0))), 1.0, 1e-9);
  EXPECT_GT(weak[0].x(), 0.0);  // the reproducible sign: largest component positive
}

TEST(WeakDirections, OpenGroundLeavesTwoWeak) {
  const auto weak = WeakTranslationDirections(
      Rotated({3.0, 1.0, 9000.0}, Eigen::Matrix3d::Identity()), Enabled());
  ASSERT_EQ(weak.size(), 2u);
  EXPECT_NEAR(std::abs(weak[0].y()), 1.0, 1e-9);  // weakest first
  EXPECT_NEAR(std::abs(weak[1].x()), 1.0, 1e-9);
}

TEST(WeakDirections, WellConditionedOrEmptyHasNone) {
  EXPECT_TRUE(WeakTranslationDirections(
                  Rotated({100.0, 200.0, 5000.0}, Eigen::Matrix3d::Identity()), Enabled())
                  .empty());
  EXPECT_TRUE(WeakTranslationDirections(Eigen::Matrix3d::Zero(), Enabled()).empty());
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(1, 1) = std::nan("");
  EXPECT_TRUE(WeakTranslationDirections(nan, Enabled()).empty());
}

TEST(WeakDirections, ThresholdIsTheConditionNumber) {
  WeakDirectionParams p = Enabled();
  p.max_condition = 1000.0;
  const Eigen::Matrix3d H = Rotated({2.0, 4000.0, 6000.0}, Eigen::Matrix3d::Identity());
  EXPECT_EQ(WeakTranslationDirections(H, p).size(), 1u);  // 6000 / 2 > 1000
  p.max_condition = 5000.0;
  EXPECT_TRUE(WeakTranslationDirections(H, p).empty());
  p.max_condition = 1.0;
  EXPECT_THROW(Validate(p), std::invalid_argument);
  p = Enabled();
  p.release_condition = 200.0;  // above max_condition
  EXPECT_THROW(Validate(p), std::invalid_argument);
}

TEST(WeakDirections, AMaskedDirectionIsReleasedOnlyWhenWellObserved) {
  const WeakDirectionParams p = Enabled();  // mask above kappa 100, release below 10
  const std::vector<Eigen::Vector3d> previous = {Eigen::Vector3d::UnitX()};
  // kappa along x is 50: not weak by itself, but still masked since it was.
  const Eigen::Matrix3d dipped = Rotated({120.0, 4000.0, 6000.0}, Eigen::Matrix3d::Identity());
  EXPECT_TRUE(WeakTranslationDirections(dipped, p).empty());
  const auto held = WeakTranslationDirections(dipped, previous, p);
  ASSERT_EQ(held.size(), 1u);
  EXPECT_NEAR(held[0].x(), 1.0, 1e-12);
  // Information along x above lambda_max / 10: released.
  const Eigen::Matrix3d observed = Rotated({700.0, 4000.0, 6000.0}, Eigen::Matrix3d::Identity());
  EXPECT_TRUE(WeakTranslationDirections(observed, previous, p).empty());
  // Weak again now: listed once, not twice.
  const Eigen::Matrix3d tunnel = Rotated({2.0, 4000.0, 6000.0}, Eigen::Matrix3d::Identity());
  EXPECT_EQ(WeakTranslationDirections(tunnel, previous, p).size(), 1u);
}

// Facing a blank wall the translation along it has a modest condition number, but all its
// information is what the fits' noise would give: weak by the noise share, not by kappa.
TEST(WeakDirections, ADirectionWithNoMoreThanTheNoisesInformationIsWeak) {
  WeakDirectionParams p;
  p.max_noise_share = 1.0;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d H = Rotated({5000.0, 150000.0, 200000.0}, R);  // kappa 40
  const Eigen::Matrix3d noise = Rotated({6000.0, 3000.0, 3000.0}, R);
  EXPECT_TRUE(WeakTranslationDirections(H, Enabled()).empty());
  Eigen::Vector3d d;
  EXPECT_NEAR(NoiseShare(H, noise, &d), 1.2, 1e-9);
  EXPECT_NEAR(std::abs(d.dot(R.col(0))), 1.0, 1e-9);
  const auto weak = NoiseWeakDirection(H, noise, {}, p);
  ASSERT_TRUE(weak.has_value());
  EXPECT_NEAR(std::abs(weak->dot(R.col(0))), 1.0, 1e-9);
  // Information above the noise's: not weak, unless it was and is still under twice it.
  const Eigen::Matrix3d seen = Rotated({9000.0, 150000.0, 200000.0}, R);  // share 0.67
  EXPECT_FALSE(NoiseWeakDirection(seen, noise, {}, p).has_value());
  EXPECT_TRUE(NoiseWeakDirection(seen, noise, {*weak}, p).has_value());
  const Eigen::Matrix3d released = Rotated({13000.0, 150000.0, 200000.0}, R);  // share 0.46
  EXPECT_FALSE(NoiseWeakDirection(released, noise, {*weak}, p).has_value());
  // Off, or the noise unknown: nothing.
  EXPECT_FALSE(NoiseWeakDirection(H, noise, {}, WeakDirectionParams()).has_value());
  EXPECT_FALSE(NoiseWeakDirection(H, Eigen::Matrix3d::Zero(), {}, p).has_value());
  EXPECT_TRUE(std::isnan(NoiseShare(Eigen::Matrix3d::Zero(), noise)));
  p.max_noise_share = -1.0;
  EXPECT_THROW(Validate(p), std::invalid_argument);
}

}  // namespace
}  // namespace ealio::lio
