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

}  // namespace
}  // namespace ealio::lio
