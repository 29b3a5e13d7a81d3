#include "degeneracy/degeneracy_score.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/pose.h"
#include "core/so3.h"
#include "degeneracy/degeneracy_error.h"

namespace ealio::degeneracy {
namespace {

using Hessian6 = Eigen::Matrix<double, 6, 6>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A block with the given eigenvalues along the axes of a fixed rotation.
Eigen::Matrix3d BlockWithEigenvalues(double a, double b, double c) {
  const Eigen::Matrix3d Q = so3::Exp(Eigen::Vector3d(0.3, -0.5, 0.8));
  return Q * Eigen::Vector3d(a, b, c).asDiagonal() * Q.transpose();
}

Hessian6 BlockDiagonal(const Eigen::Matrix3d& H_tt, const Eigen::Matrix3d& H_rr) {
  Hessian6 H = Hessian6::Zero();
  H.block<3, 3>(kPos, kPos) = H_tt;
  H.block<3, 3>(kRot, kRot) = H_rr;
  return H;
}

DegeneracyParams WithMapping(ScoreMapping mapping) {
  DegeneracyParams p;
  p.mapping = mapping;
  return p;
}

TEST(AnalyzeBlock, KappaIsTheRatioOfExtremeEigenvalues) {
  const BlockConditioning c = AnalyzeBlock(BlockWithEigenvalues(2.0, 50.0, 8.0), 1e-6);
  EXPECT_NEAR(c.kappa, 25.0, 1e-9);
  EXPECT_NEAR(c.singular_values(0), 50.0, 1e-9);
  EXPECT_NEAR(c.singular_values(1), 8.0, 1e-9);
  EXPECT_NEAR(c.singular_values(2), 2.0, 1e-9);
  // The eigenvalue 2 lies along Q's first column.
  const Eigen::Vector3d q0 = so3::Exp(Eigen::Vector3d(0.3, -0.5, 0.8)).col(0);
  EXPECT_NEAR(std::abs(c.weakest_direction.dot(q0)), 1.0, 1e-9);
  Eigen::Index largest = 0;
  c.weakest_direction.cwiseAbs().maxCoeff(&largest);
  EXPECT_GT(c.weakest_direction(largest), 0.0);  // the documented sign convention
}

// Eq. (10)'s epsilon: a singular block gives lambda_max / epsilon, not a division by zero.
TEST(AnalyzeBlock, EpsilonGuardsASingularBlock) {
  const BlockConditioning c = AnalyzeBlock(BlockWithEigenvalues(0.0, 4.0, 4.0), 1e-3);
  EXPECT_NEAR(c.kappa, 4.0 / 1e-3, 1e-3);
  EXPECT_TRUE(std::isfinite(c.kappa));
  // Rank 2 exactly: round-off must not push kappa past lambda_max / epsilon either.
  EXPECT_NEAR(AnalyzeBlock(BlockWithEigenvalues(0.0, 0.0, 9.0), 1e-6).kappa, 9e6, 1.0);
}

// A block with no information at all is the degenerate limit, not "perfectly conditioned".
TEST(AnalyzeBlock, ZeroBlockIsFullyDegenerate) {
  EXPECT_EQ(AnalyzeBlock(Eigen::Matrix3d::Zero(), 1e-6).kappa, kInf);
  // The limit of each mapping: 0 under the default (log), 1/e under eq. (11)'s shape.
  EXPECT_EQ(AssessDegeneracy(Hessian6::Zero(), std::nullopt).s_deg, 0.0);
  const DegeneracyAssessment a =
      AssessDegeneracy(Hessian6::Zero(), std::nullopt, WithMapping(ScoreMapping::kObservability));
  EXPECT_NEAR(a.s_deg, std::exp(-1.0), 1e-15);
}

TEST(AnalyzeBlock, RejectsNonFiniteEntries) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(AnalyzeBlock(m, 1e-6), DegeneracyError);
}

// Eq. (11), hand-computed: kappa = 4 gives 1 - 1/kappa = 0.75.
TEST(ConditionScore, HandComputedValues) {
  EXPECT_NEAR(ConditionScore(4.0, WithMapping(ScoreMapping::kObservability)), std::exp(-0.75),
              1e-15);
  EXPECT_NEAR(ConditionScore(4.0, WithMapping(ScoreMapping::kLiteral)), 1.0 - std::exp(-0.75),
              1e-15);
  DegeneracyParams log = WithMapping(ScoreMapping::kLogObservability);
  log.log_decades = 2.0;
  EXPECT_NEAR(ConditionScore(100.0, log), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(ConditionScore(1e4, log), std::exp(-2.0), 1e-15);
  // max(kappa, 1): below 1 is the same as 1.
  EXPECT_EQ(ConditionScore(0.3, WithMapping(ScoreMapping::kObservability)), 1.0);
  EXPECT_EQ(ConditionScore(0.3, WithMapping(ScoreMapping::kLiteral)), 0.0);
}

TEST(ConditionScore, BoundsAndMonotonicity) {
  const double e_inv = std::exp(-1.0);
  struct Case {
    ScoreMapping mapping;
    double at_one, at_infinity;
    bool decreasing;
  };
  for (const Case& c : {Case{ScoreMapping::kObservability, 1.0, e_inv, true},
                        Case{ScoreMapping::kLiteral, 0.0, 1.0 - e_inv, false},
                        Case{ScoreMapping::kLogObservability, 1.0, 0.0, true}}) {
    const DegeneracyParams p = WithMapping(c.mapping);
    EXPECT_NEAR(ConditionScore(1.0, p), c.at_one, 1e-15);
    EXPECT_NEAR(ConditionScore(kInf, p), c.at_infinity, 1e-15);
    double previous = ConditionScore(1.0, p);
    for (double kappa = 1.5; kappa < 1e12; kappa *= 1.5) {
      const double s = ConditionScore(kappa, p);
      EXPECT_EQ(s < previous, c.decreasing) << "kappa " << kappa;
      EXPECT_NE(s, previous) << "kappa " << kappa;
      EXPECT_GE(s, std::min(c.at_one, c.at_infinity));
      EXPECT_LE(s, std::max(c.at_one, c.at_infinity));
      previous = s;
    }
  }
}

TEST(ConditionScore, RejectsNanAndNegativeKappa) {
  EXPECT_THROW(ConditionScore(std::nan(""), {}), DegeneracyError);
  EXPECT_THROW(ConditionScore(-1.0, {}), DegeneracyError);
}

TEST(AngleScore, IsExpOfMinusTheMeanResidual) {
  EXPECT_EQ(AngleScore(0.0), 1.0);
  EXPECT_NEAR(AngleScore(0.5), std::exp(-0.5), 1e-15);
  EXPECT_GT(AngleScore(0.1), AngleScore(0.2));
  EXPECT_THROW(AngleScore(-0.01), DegeneracyError);
  EXPECT_THROW(AngleScore(kInf), DegeneracyError);
}

// Eqs. (10)-(15) end to end on eigenvalues chosen by hand: kappa_t = 4, kappa_r = 10, under
// eq. (11)'s own shape (the default log mapping is checked on the same values below).
TEST(AssessDegeneracy, HandComputedEndToEnd) {
  DegeneracyParams p = WithMapping(ScoreMapping::kObservability);
  p.alpha = 0.3;
  p.gamma = 0.6;
  const Hessian6 H =
      BlockDiagonal(BlockWithEigenvalues(1.0, 2.0, 4.0), BlockWithEigenvalues(5.0, 50.0, 20.0));
  const DegeneracyAssessment a = AssessDegeneracy(H, 0.2, p);
  const double s_t = std::exp(-0.75), s_r = std::exp(-0.9);
  EXPECT_NEAR(a.translation.kappa, 4.0, 1e-9);
  EXPECT_NEAR(a.rotation.kappa, 10.0, 1e-9);
  EXPECT_NEAR(a.s_t, s_t, 1e-12);
  EXPECT_NEAR(a.s_r, s_r, 1e-12);
  EXPECT_NEAR(a.s_struct, 0.3 * s_r + 0.7 * s_t, 1e-12);
  ASSERT_TRUE(a.s_angle.has_value());
  EXPECT_NEAR(*a.s_angle, std::exp(-0.2), 1e-15);
  EXPECT_NEAR(a.s_deg, 0.6 * (0.3 * s_r + 0.7 * s_t) + 0.4 * std::exp(-0.2), 1e-12);

  p.mapping = ScoreMapping::kLogObservability;  // log_decades 2
  const DegeneracyAssessment b = AssessDegeneracy(H, 0.2, p);
  EXPECT_NEAR(b.s_t, std::exp(-std::log10(4.0) / 2), 1e-12);
  EXPECT_NEAR(b.s_r, std::exp(-0.5), 1e-12);
}

// The blocks are read in core/pose.h's order: translation first.
TEST(AssessDegeneracy, ReadsTranslationThenRotationBlocks) {
  const Hessian6 H =
      BlockDiagonal(BlockWithEigenvalues(1.0, 1.0, 3.0), BlockWithEigenvalues(1.0, 1.0, 7.0));
  const DegeneracyAssessment a = AssessDegeneracy(H, std::nullopt);
  EXPECT_NEAR(a.translation.kappa, 3.0, 1e-9);
  EXPECT_NEAR(a.rotation.kappa, 7.0, 1e-9);
}

TEST(AssessDegeneracy, WithoutAngleResidualsSdegIsSstruct) {
  const Hessian6 H =
      BlockDiagonal(BlockWithEigenvalues(1.0, 2.0, 4.0), BlockWithEigenvalues(1.0, 3.0, 9.0));
  const DegeneracyAssessment a = AssessDegeneracy(H, std::nullopt);
  EXPECT_FALSE(a.s_angle.has_value());
  EXPECT_EQ(a.s_deg, a.s_struct);
}

// The off-diagonal blocks H_rt do not enter eq. (10).
TEST(AssessDegeneracy, IgnoresCrossBlocks) {
  Hessian6 H =
      BlockDiagonal(BlockWithEigenvalues(2.0, 2.0, 4.0), BlockWithEigenvalues(1.0, 3.0, 9.0));
  const double before = AssessDegeneracy(H, 0.0).s_deg;
  H.block<3, 3>(kPos, kRot) = 0.5 * Eigen::Matrix3d::Identity();
  H.block<3, 3>(kRot, kPos) = 0.5 * Eigen::Matrix3d::Identity();
  EXPECT_EQ(AssessDegeneracy(H, 0.0).s_deg, before);
}

TEST(AssessDegeneracy, RejectsBadInput) {
  Hessian6 H = Hessian6::Identity();
  EXPECT_THROW(AssessDegeneracy(H, -0.1), DegeneracyError);
  EXPECT_THROW(AssessDegeneracy(H, std::nan("")), DegeneracyError);
  H(0, 5) = 1.0;  // not symmetric
  EXPECT_THROW(AssessDegeneracy(H, 0.0), DegeneracyError);
  H(0, 5) = kInf;
  EXPECT_THROW(AssessDegeneracy(H, 0.0), DegeneracyError);
}

TEST(DegeneracyParams, ValidateNamesTheField) {
  const auto message = [](DegeneracyParams p) -> std::string {
    try {
      Validate(p);
    } catch (const DegeneracyError& e) {
      return e.what();
    }
    return "";
  };
  DegeneracyParams p;
  EXPECT_EQ(message(p), "");
  p.alpha = 1.5;
  EXPECT_NE(message(p).find("alpha"), std::string::npos);
  p = {};
  p.gamma = -0.1;
  EXPECT_NE(message(p).find("gamma"), std::string::npos);
  p = {};
  p.epsilon = 0.0;
  EXPECT_NE(message(p).find("epsilon"), std::string::npos);
  p = {};
  p.log_decades = -1.0;
  EXPECT_NE(message(p).find("log_decades"), std::string::npos);
}

}  // namespace
}  // namespace ealio::degeneracy
