#include "factors/loss.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

namespace ealio::factors {
namespace {

double Rho(const ceres::LossFunction& loss, double s) {
  double rho[3];
  loss.Evaluate(s, rho);
  return rho[0];
}

TEST(LossTest, NoneGivesNullptr) { EXPECT_EQ(MakeLoss(LossParams{}), nullptr); }

TEST(LossTest, HuberIsQuadraticInsideAndLinearOutside) {
  const std::unique_ptr<ceres::LossFunction> loss(MakeLoss({LossType::kHuber, 0.5}));
  ASSERT_NE(loss, nullptr);
  EXPECT_DOUBLE_EQ(Rho(*loss, 0.1), 0.1);                                // s <= scale^2
  EXPECT_DOUBLE_EQ(Rho(*loss, 4.0), 2.0 * 0.5 * std::sqrt(4.0) - 0.25);  // 2 b sqrt(s) - b^2
}

TEST(LossTest, CauchyIsLogarithmic) {
  const std::unique_ptr<ceres::LossFunction> loss(MakeLoss({LossType::kCauchy, 2.0}));
  ASSERT_NE(loss, nullptr);
  EXPECT_NEAR(Rho(*loss, 8.0), 4.0 * std::log1p(8.0 / 4.0), 1e-12);
}

TEST(LossTest, RejectsBadScaleAndNames) {
  EXPECT_THROW(MakeLoss({LossType::kHuber, 0.0}), std::invalid_argument);
  EXPECT_THROW(MakeLoss({LossType::kCauchy, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(LossTypeFromString("tukey"), std::invalid_argument);
  EXPECT_EQ(LossTypeFromString("huber"), LossType::kHuber);
  EXPECT_EQ(LossTypeFromString("cauchy"), LossType::kCauchy);
  EXPECT_EQ(LossTypeFromString("none"), LossType::kNone);
}

}  // namespace
}  // namespace ealio::factors
