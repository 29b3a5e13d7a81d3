#include "eval/statistics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "eval/eval_error.h"

namespace ealio::eval {
namespace {

TEST(Statistics, MatchesHandComputedValues) {
  // e = {3, 1, 4, 1, 5}: sum 14, mean 2.8, sse 52, rmse sqrt(10.4), sorted {1, 1, 3, 4, 5} ->
  // median 3, population variance 52/5 - 2.8^2 = 2.56 -> std 1.6.
  const ErrorStats s = ComputeStats({3, 1, 4, 1, 5});
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 2.8);
  EXPECT_DOUBLE_EQ(s.sse, 52.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(10.4));
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_NEAR(s.std, 1.6, 1e-15);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
}

TEST(Statistics, EvenCountMedianIsMeanOfMiddlePair) {
  EXPECT_DOUBLE_EQ(ComputeStats({4, 1, 3, 2}).median, 2.5);
}

TEST(Statistics, StdIsPopulationNotSample) {
  // {0, 2}: population std 1, sample std sqrt(2).
  EXPECT_DOUBLE_EQ(ComputeStats({0, 2}).std, 1.0);
}

TEST(Statistics, StdStaysAccurateForLargeMeanSmallSpread) {
  const ErrorStats s = ComputeStats({1e8 + 1, 1e8 - 1, 1e8 + 1, 1e8 - 1});
  EXPECT_NEAR(s.std, 1.0, 1e-9);
}

TEST(Statistics, RejectsEmptyAndNonFinite) {
  try {
    ComputeStats({});
    FAIL() << "expected EvalError";
  } catch (const EvalError& e) {
    EXPECT_EQ(e.code(), EvalErrorCode::kEmptyTrajectory);
  }
  EXPECT_THROW(ComputeStats({1.0, std::numeric_limits<double>::quiet_NaN()}), EvalError);
}

}  // namespace
}  // namespace ealio::eval
