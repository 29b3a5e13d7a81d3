// Jacobian and behaviour tests of the LiDAR residuals (GICP, point-to-plane, angle), each in
// its per-point and batched shape.
#include <cmath>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "factor_test_utils.h"
#include "factors/angle_factor.h"
#include "factors/gicp_factor.h"
#include "factors/point_to_plane_factor.h"
#include "factors/pose_manifold.h"

namespace ealio::factors {
namespace {

using testing::CheckJacobians;
using testing::RandomCovariance;
using testing::RandomPose;
using testing::RandomRotation;
using testing::RandomUnit;
using testing::RandomVector;

enum class Kind { kGicp, kGicpAlongNormal, kPointToPlane, kAngleDot, kAngleCross };

template <class Term>
std::vector<Term> RandomTerms(std::mt19937* rng, const Eigen::Matrix3d& R_lin, int n);

template <>
std::vector<GicpTerm> RandomTerms(std::mt19937* rng, const Eigen::Matrix3d& R_lin, int n) {
  std::vector<GicpTerm> terms;
  for (int i = 0; i < n; ++i) {
    terms.push_back(GicpTerm::Create(RandomVector(rng, 20.0), RandomCovariance(rng, 1e-4, 1e-2),
                                     RandomVector(rng, 20.0), RandomCovariance(rng, 1e-4, 1e-2),
                                     R_lin, GicpParams{1e-6, 0.7}));
  }
  return terms;
}

std::vector<GicpTerm> RandomAlongNormalTerms(std::mt19937* rng, const Eigen::Matrix3d& R_lin,
                                             int n) {
  std::vector<GicpTerm> terms;
  for (int i = 0; i < n; ++i) {
    terms.push_back(GicpTerm::CreateAlongNormal(
        RandomVector(rng, 20.0), RandomCovariance(rng, 1e-4, 1e-2), RandomVector(rng, 20.0),
        RandomCovariance(rng, 1e-4, 1e-2), RandomUnit(rng), R_lin, GicpParams{1e-6, 0.7}));
  }
  return terms;
}

template <>
std::vector<PointToPlaneTerm> RandomTerms(std::mt19937* rng, const Eigen::Matrix3d&, int n) {
  std::vector<PointToPlaneTerm> terms;
  for (int i = 0; i < n; ++i) {
    terms.push_back(PointToPlaneTerm::Create(RandomVector(rng, 20.0), RandomUnit(rng),
                                             RandomVector(rng, 20.0), 0.8));
  }
  return terms;
}

AngleObservation RandomObservation(std::mt19937* rng) {
  std::uniform_real_distribution<double> scale(0.1, 2.0);
  return {scale(*rng) * RandomUnit(rng), RandomUnit(rng)};
}

template <>
std::vector<AngleTerm> RandomTerms(std::mt19937* rng, const Eigen::Matrix3d& R_lin, int n) {
  std::vector<AngleTerm> terms;
  for (int i = 0; i < n; ++i) {
    terms.emplace_back(AngleGeometry(RandomObservation(rng), R_lin, AngleParams{}));
  }
  return terms;
}

template <>
std::vector<AngleCrossTerm> RandomTerms(std::mt19937* rng, const Eigen::Matrix3d& R_lin, int n) {
  AngleParams params;
  params.type = AngleResidualType::kCross;
  params.weight = 1.5;
  std::vector<AngleCrossTerm> terms;
  for (int i = 0; i < n; ++i) {
    terms.emplace_back(AngleGeometry(RandomObservation(rng), R_lin, params));
  }
  return terms;
}

template <class Term>
std::unique_ptr<ceres::CostFunction> Make(bool batched, std::mt19937* rng,
                                          const Eigen::Matrix3d& R_lin) {
  if (batched) return std::make_unique<BatchFactor<Term>>(RandomTerms<Term>(rng, R_lin, 5));
  return std::make_unique<PointFactor<Term>>(RandomTerms<Term>(rng, R_lin, 1).front());
}

std::unique_ptr<ceres::CostFunction> MakeFactor(Kind kind, bool batched, std::mt19937* rng,
                                                const Eigen::Matrix3d& R_lin) {
  switch (kind) {
    case Kind::kGicp:
      return Make<GicpTerm>(batched, rng, R_lin);
    case Kind::kGicpAlongNormal:
      if (batched) return std::make_unique<GicpBatchFactor>(RandomAlongNormalTerms(rng, R_lin, 5));
      return std::make_unique<GicpFactor>(RandomAlongNormalTerms(rng, R_lin, 1).front());
    case Kind::kPointToPlane:
      return Make<PointToPlaneTerm>(batched, rng, R_lin);
    case Kind::kAngleDot:
      return Make<AngleTerm>(batched, rng, R_lin);
    case Kind::kAngleCross:
      return Make<AngleCrossTerm>(batched, rng, R_lin);
  }
  return nullptr;
}

struct Case {
  Kind kind;
  bool batched;
  std::string name;
};

// gtest prints the case by its name instead of its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class LidarFactorTest : public ::testing::TestWithParam<Case> {
 protected:
  PoseManifold manifold_;
};

TEST_P(LidarFactorTest, JacobianMatchesNumericAt100RandomStates) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 100; ++trial) {
    const std::vector<double> pose = RandomPose(&rng);
    // Linearise near (not at) the evaluation pose, as after a solver step.
    const Eigen::Matrix3d R_lin =
        PoseRotation(pose.data()).toRotationMatrix() * so3::Exp(RandomVector(&rng, 0.1));
    const auto f = MakeFactor(GetParam().kind, GetParam().batched, &rng, R_lin);
    const auto report = CheckJacobians(*f, {&manifold_}, {pose});
    ASSERT_TRUE(report.evaluated) << report.log;
    EXPECT_LT(report.max_relative_error, 1e-6) << "trial " << trial << "\n" << report.log;
    EXPECT_EQ(report.residual_mismatch, 0.0);
  }
}

TEST_P(LidarFactorTest, SeventhJacobianColumnIsZero) {
  std::mt19937 rng(7);
  const std::vector<double> pose = RandomPose(&rng);
  const auto f = MakeFactor(GetParam().kind, GetParam().batched, &rng,
                            PoseRotation(pose.data()).toRotationMatrix());
  std::vector<double> r(f->num_residuals()), J(f->num_residuals() * kPoseSize, 1.0);
  const double* params[] = {pose.data()};
  double* jacs[] = {J.data()};
  ASSERT_TRUE(f->Evaluate(params, r.data(), jacs));
  for (int i = 0; i < f->num_residuals(); ++i) EXPECT_EQ(J[i * kPoseSize + 6], 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    AllFactors, LidarFactorTest,
    ::testing::Values(Case{Kind::kGicp, false, "Gicp"}, Case{Kind::kGicp, true, "GicpBatch"},
                      Case{Kind::kGicpAlongNormal, false, "GicpAlongNormal"},
                      Case{Kind::kGicpAlongNormal, true, "GicpAlongNormalBatch"},
                      Case{Kind::kPointToPlane, false, "PointToPlane"},
                      Case{Kind::kPointToPlane, true, "PointToPlaneBatch"},
                      Case{Kind::kAngleDot, false, "AngleDot"},
                      Case{Kind::kAngleDot, true, "AngleDotBatch"},
                      Case{Kind::kAngleCross, false, "AngleCross"},
                      Case{Kind::kAngleCross, true, "AngleCrossBatch"}),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// The check itself fails on a Jacobian that is slightly wrong (here the rotation part of the
// point-to-plane Jacobian scaled by 1 + 1e-5), so the passing checks above mean something.
class WrongJacobian : public ceres::SizedCostFunction<1, kPoseSize> {
 public:
  explicit WrongJacobian(const PointToPlaneTerm& term) : f_(term) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    f_.Evaluate(x, r, J);
    if (J != nullptr && J[0] != nullptr) {
      for (int i = kRot; i < kRot + 3; ++i) J[0][i] *= 1.0 + 1e-5;
    }
    return true;
  }

 private:
  PointToPlaneFactor f_;
};

TEST(JacobianCheckTest, DetectsASlightlyWrongJacobian) {
  std::mt19937 rng(8);
  const std::vector<double> pose = RandomPose(&rng);
  const WrongJacobian f(RandomTerms<PointToPlaneTerm>(&rng, Eigen::Matrix3d::Identity(), 1)[0]);
  const PoseManifold manifold;
  EXPECT_GT(CheckJacobians(f, {&manifold}, {pose}).max_relative_error, 1e-6);
}

// The batch evaluates exactly the stacked per-point residuals and Jacobians.
template <class Term>
void ExpectBatchEqualsStack() {
  std::mt19937 rng(3);
  const std::vector<double> pose = RandomPose(&rng);
  const auto terms = RandomTerms<Term>(&rng, PoseRotation(pose.data()).toRotationMatrix(), 4);
  const BatchFactor<Term> batch(terms);
  constexpr int k = Term::kResiduals;
  std::vector<double> rb(4 * k), Jb(4 * k * kPoseSize);
  const double* params[] = {pose.data()};
  double* jb[] = {Jb.data()};
  ASSERT_TRUE(batch.Evaluate(params, rb.data(), jb));
  for (int i = 0; i < 4; ++i) {
    const PointFactor<Term> single(terms[i]);
    std::vector<double> r(k), J(k * kPoseSize);
    double* j[] = {J.data()};
    ASSERT_TRUE(single.Evaluate(params, r.data(), j));
    for (int a = 0; a < k; ++a) EXPECT_EQ(r[a], rb[i * k + a]);
    for (int a = 0; a < k * kPoseSize; ++a) EXPECT_EQ(J[a], Jb[i * k * kPoseSize + a]);
  }
}

TEST(BatchFactorTest, EqualsStackedPointFactors) {
  ExpectBatchEqualsStack<GicpTerm>();
  ExpectBatchEqualsStack<PointToPlaneTerm>();
  ExpectBatchEqualsStack<AngleTerm>();
  ExpectBatchEqualsStack<AngleCrossTerm>();
}

TEST(BatchFactorTest, RejectsAnEmptyBatch) {
  EXPECT_THROW(GicpBatchFactor(std::vector<GicpTerm>{}), std::invalid_argument);
  EXPECT_THROW(CreateAngleBatchFactor({}, Eigen::Matrix3d::Identity()), std::invalid_argument);
}

TEST(BatchFactorTest, MakeBatchFactorsSplitsIntoChunks) {
  std::mt19937 rng(12);
  const auto terms = RandomTerms<PointToPlaneTerm>(&rng, Eigen::Matrix3d::Identity(), 10);
  const auto batches = MakeBatchFactors(terms, 4);
  ASSERT_EQ(batches.size(), 3u);
  EXPECT_EQ(batches[0]->num_residuals(), 4);
  EXPECT_EQ(batches[1]->num_residuals(), 4);
  EXPECT_EQ(batches[2]->num_residuals(), 2);
  // The chunks hold the terms in order: the last chunk's residuals are terms 8 and 9.
  const std::vector<double> pose = RandomPose(&rng);
  const double* params[] = {pose.data()};
  double r[2], expected;
  ASSERT_TRUE(batches[2]->Evaluate(params, r, nullptr));
  PointToPlaneFactor(terms[9]).Evaluate(params, &expected, nullptr);
  EXPECT_EQ(r[1], expected);
  EXPECT_THROW(MakeBatchFactors(terms, 0), std::invalid_argument);
}

TEST(GicpTermTest, SqrtInformationInvertsTheCombinedCovariance) {
  std::mt19937 rng(11);
  const Eigen::Matrix3d R = RandomRotation(&rng).toRotationMatrix();
  const Eigen::Matrix3d cb = RandomCovariance(&rng, 1e-4, 1e-2);
  const Eigen::Matrix3d cm = RandomCovariance(&rng, 1e-4, 1e-2);
  const GicpTerm term = GicpTerm::Create(Eigen::Vector3d::Ones(), cb, Eigen::Vector3d::Zero(), cm,
                                         R, GicpParams{1e-3, 1.0});
  const Eigen::Matrix3d L = term.sqrt_information();
  const Eigen::Matrix3d cov = cm + R * cb * R.transpose() + 1e-3 * Eigen::Matrix3d::Identity();
  EXPECT_LT((L.transpose() * L * cov - Eigen::Matrix3d::Identity()).norm(), 1e-9);
}

TEST(GicpTermTest, ResidualIsWhitenedOffset) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const GicpTerm term =
      GicpTerm::Create(Eigen::Vector3d(1, 2, 3), 0.5 * I, Eigen::Vector3d(1, 0, 0), 0.5 * I, I,
                       GicpParams{0.0, 1.0});
  double r[3];
  term.Evaluate(I, Eigen::Vector3d(0, -2, 0), r, nullptr);  // point lands at (1, 0, 3)
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(r[2], 3.0, 1e-12);  // unit covariance: plain offset
}

TEST(GicpTermTest, RejectsBadInput) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d p = Eigen::Vector3d::Ones();
  const Eigen::Vector3d nan(std::nan(""), 0, 0);
  EXPECT_THROW(GicpTerm::Create(nan, I, p, I, I), std::invalid_argument);
  EXPECT_THROW(GicpTerm::Create(p, I, p, I * std::nan(""), I), std::invalid_argument);
  EXPECT_THROW(GicpTerm::Create(p, -I, p, -I, I, GicpParams{0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(GicpTerm::Create(p, I, p, I, I, GicpParams{1e-6, -1.0}), std::invalid_argument);
}

// The translation block of J^T J of one term at a random state.
Eigen::Matrix3d TranslationInformation(const GicpTerm& term, std::mt19937* rng) {
  const std::vector<double> pose = RandomPose(rng);
  double r[3];
  Eigen::Matrix<double, 3, kPoseSize, Eigen::RowMajor> J;
  term.Evaluate(PoseRotation(pose.data()).toRotationMatrix(), PosePosition(pose.data()), r,
                J.data());
  const Eigen::Matrix3d J_t = J.block<3, 3>(0, kPos);
  return J_t.transpose() * J_t;
}

TEST(GicpTermTest, AlongNormalHasNoInformationAlongThePlane) {
  std::mt19937 rng(5);
  const Eigen::Matrix3d R = RandomRotation(&rng).toRotationMatrix();
  const Eigen::Vector3d n = RandomUnit(&rng);
  // The plane-regularised covariances of two planes of normal n, as the map and VSCE make them.
  const Eigen::Matrix3d plane = Eigen::Matrix3d::Identity() - (1.0 - 1e-3) * n * n.transpose();
  const Eigen::Matrix3d cb = R.transpose() * plane * R;
  const GicpParams params{1e-6, 1.0};
  const Eigen::Vector3d p = RandomVector(&rng, 10.0), mu = RandomVector(&rng, 10.0);
  const Eigen::Matrix3d H_full =
      TranslationInformation(GicpTerm::Create(p, cb, mu, plane, R, params), &rng);
  const Eigen::Matrix3d H_normal =
      TranslationInformation(GicpTerm::CreateAlongNormal(p, cb, mu, plane, n, R, params), &rng);
  const Eigen::Vector3d in_plane = n.unitOrthogonal(), in_plane2 = n.cross(in_plane);
  // The full term's information along the plane: 1 / (1 + 1 + eps) m^-2.
  EXPECT_NEAR(in_plane.dot(H_full * in_plane), 0.5, 1e-5);
  EXPECT_NEAR(in_plane.dot(H_normal * in_plane), 0.0, 1e-9);
  EXPECT_NEAR(in_plane2.dot(H_normal * in_plane2), 0.0, 1e-9);
  // Along the normal both carry the same information, 1 / (2e-3 + eps).
  EXPECT_NEAR(n.dot(H_normal * n), n.dot(H_full * n), 1e-6 * n.dot(H_full * n));
  EXPECT_NEAR(n.dot(H_normal * n), 1.0 / (2e-3 + 1e-6), 1e-3);
}

TEST(GicpTermTest, AlongNormalResidualIsTheNormalOffset) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const GicpTerm term =
      GicpTerm::CreateAlongNormal(Eigen::Vector3d(1, 2, 3), 0.5 * I, Eigen::Vector3d::Zero(),
                                  0.5 * I, Eigen::Vector3d::UnitZ(), I, {0.0, 1.0});
  double r[3];
  term.Evaluate(I, Eigen::Vector3d::Zero(), r, nullptr);
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(r[2], 3.0, 1e-12);  // unit variance along z: the plain offset along the normal
  EXPECT_THROW(GicpTerm::CreateAlongNormal(Eigen::Vector3d::Ones(), I, Eigen::Vector3d::Zero(), I,
                                           Eigen::Vector3d(0, 0, 2), I),
               std::invalid_argument);
}

// A tunnel-like mask: the residuals must not see translation along d.
std::shared_ptr<TranslationMask> MaskAlong(const Eigen::Vector3d& d,
                                           const Eigen::Vector3d& anchor) {
  auto mask = std::make_shared<TranslationMask>();
  mask->Set({d}, anchor);
  return mask;
}

TEST(TranslationMaskTest, MaskedFactorsJacobiansMatchNumeric) {
  std::mt19937 rng(21);
  PoseManifold manifold;
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<double> pose = RandomPose(&rng);
    const Eigen::Matrix3d R_lin = PoseRotation(pose.data()).toRotationMatrix();
    const auto mask = MaskAlong(RandomUnit(&rng), RandomVector(&rng, 5.0));
    const GicpBatchFactor gicp(RandomTerms<GicpTerm>(&rng, R_lin, 4), mask);
    const PointFactor<PointToPlaneTerm> plane(RandomTerms<PointToPlaneTerm>(&rng, R_lin, 1).front(),
                                              mask);
    for (const ceres::CostFunction* f : {static_cast<const ceres::CostFunction*>(&gicp),
                                         static_cast<const ceres::CostFunction*>(&plane)}) {
      const auto report = CheckJacobians(*f, {&manifold}, {pose});
      ASSERT_TRUE(report.evaluated) << report.log;
      EXPECT_LT(report.max_relative_error, 1e-6) << "trial " << trial << "\n" << report.log;
    }
  }
}

TEST(TranslationMaskTest, MaskedFactorIgnoresTranslationAlongTheMask) {
  std::mt19937 rng(22);
  std::vector<double> pose = RandomPose(&rng);
  const Eigen::Matrix3d R_lin = PoseRotation(pose.data()).toRotationMatrix();
  const Eigen::Vector3d d = RandomUnit(&rng);
  const auto mask = MaskAlong(d, PosePosition(pose.data()));
  const GicpBatchFactor masked(RandomTerms<GicpTerm>(&rng, R_lin, 6), mask);
  const int n = masked.num_residuals();
  std::vector<double> r0(n), r1(n), J(n * kPoseSize);
  const double* params[] = {pose.data()};
  double* jacs[] = {J.data()};
  ASSERT_TRUE(masked.Evaluate(params, r0.data(), jacs));
  for (int k = 0; k < 3; ++k) pose[k] += 0.7 * d(k);  // slide along the masked direction
  ASSERT_TRUE(masked.Evaluate(params, r1.data(), nullptr));
  for (int i = 0; i < n; ++i) EXPECT_NEAR(r0[i], r1[i], 1e-9);
  // J_t d = 0: no information along d.
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d row(J[i * kPoseSize + kPos], J[i * kPoseSize + kPos + 1],
                              J[i * kPoseSize + kPos + 2]);
    EXPECT_NEAR(row.dot(d), 0.0, 1e-9);
  }
  // Inactive, the same factor sees the slide.
  mask->active = false;
  ASSERT_TRUE(masked.Evaluate(params, r1.data(), nullptr));
  double moved = 0.0;
  for (int i = 0; i < n; ++i) moved += std::abs(r1[i] - r0[i]);
  EXPECT_GT(moved, 1e-3);
}

TEST(TranslationMaskTest, SetOrthonormalisesAndSkipsRepeats) {
  TranslationMask mask;
  mask.Set({Eigen::Vector3d::UnitX(), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(1, 1, 0)},
           Eigen::Vector3d::Zero());
  EXPECT_TRUE(mask.active);
  const Eigen::Matrix3d expected = Eigen::Vector3d::UnitZ() * Eigen::Vector3d::UnitZ().transpose();
  EXPECT_LT((mask.projector - expected).norm(), 1e-12);
  mask.Set({}, Eigen::Vector3d::Zero());
  EXPECT_FALSE(mask.active);
  EXPECT_LT((mask.projector - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(PointToPlaneTermTest, ResidualIsSignedDistanceTimesWeight) {
  const PointToPlaneTerm term = PointToPlaneTerm::Create(
      Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0, 0, 2.0), Eigen::Vector3d(3, 4, 1.0), 2.0);
  double r;
  term.Evaluate(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1.0), &r, nullptr);
  EXPECT_NEAR(r, 2.0 * 0.5, 1e-12);  // point at z = 1.5, plane z = 1, normal normalised
}

TEST(PointToPlaneTermTest, RejectsBadInput) {
  const Eigen::Vector3d p = Eigen::Vector3d::Ones();
  EXPECT_THROW(PointToPlaneTerm::Create(p, Eigen::Vector3d::Zero(), p), std::invalid_argument);
  EXPECT_THROW(PointToPlaneTerm::Create(p, p, Eigen::Vector3d(0, std::nan(""), 0)),
               std::invalid_argument);
  EXPECT_THROW(PointToPlaneTerm::Create(p, p, p, -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace ealio::factors
