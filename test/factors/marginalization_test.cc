// Marginalisation: the prior's Hessian and gradient equal the Schur complement of the full
// problem's, and solving (full) vs (prior + remaining) gives the same kept states.
#include <memory>
#include <random>
#include <vector>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "factor_test_utils.h"
#include "factors/gicp_factor.h"
#include "factors/imu_factor.h"
#include "factors/marginalization_info.h"
#include "factors/pose_manifold.h"
#include "imu_test_motion.h"

namespace ealio::factors {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using testing::RandomCovariance;
using testing::RandomVector;

// r = A x + B y - z over two 3-vectors (B empty for one block): a linear problem.
class LinearFactor : public ceres::CostFunction {
 public:
  LinearFactor(const Eigen::Matrix3d& A, const Eigen::Matrix3d* B, const Vector3d& z)
      : A_(A), B_(B ? *B : Eigen::Matrix3d::Zero()), two_(B != nullptr), z_(z) {
    set_num_residuals(3);
    mutable_parameter_block_sizes()->push_back(3);
    if (two_) mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    Eigen::Map<Vector3d> res(r);
    res = A_ * Eigen::Map<const Vector3d>(x[0]) - z_;
    if (two_) res += B_ * Eigen::Map<const Vector3d>(x[1]);
    using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    if (J && J[0]) Eigen::Map<RowMajor3>(J[0], 3, 3) = A_;
    if (J && two_ && J[1]) Eigen::Map<RowMajor3>(J[1], 3, 3) = B_;
    return true;
  }

 private:
  Eigen::Matrix3d A_, B_;
  bool two_;
  Vector3d z_;
};

// JᵀJ and Jᵀr of a problem over the given blocks, as Ceres forms them (tangent, loss applied).
void Linearise(ceres::Problem* problem, const std::vector<double*>& blocks, MatrixXd* H,
               VectorXd* g) {
  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = blocks;
  std::vector<double> residuals, gradient;
  ceres::CRSMatrix crs;
  problem->Evaluate(options, nullptr, &residuals, &gradient, &crs);
  MatrixXd J = MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
  }
  *H = J.transpose() * J;
  *g = Eigen::Map<VectorXd>(gradient.data(), gradient.size());
}

// A three-state window: IMU factors 0-1 and 1-2 and GICP factors on each pose.
class WindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(17);
    const Vector3d ba(0.02, -0.01, 0.03), bg(0.001, 0.002, -0.003);
    for (int k = 0; k < 3; ++k) {
      const NavState s = motion_.State(0.2 * k, ba, bg);
      pose_[k] = testing::PoseBlock(s);
      sb_[k] = testing::SpeedBiasBlock(s);
    }
    for (int k = 0; k < 2; ++k) {
      std::vector<ImuSample> samples;
      for (int i = 0; i <= 200; ++i)
        samples.push_back(motion_.Imu(0.2 * k + 0.001 * i, 9.80665, ba, bg));
      Preintegration pre(ba, bg, ImuNoiseParams{});
      pre.IntegrateSamples(samples, 0.2 * k, 0.2 * (k + 1));
      imu_.push_back(std::make_unique<ImuFactor>(pre));
    }
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix3d R = PoseRotation(pose_[k].data()).toRotationMatrix();
      std::vector<GicpTerm> terms;
      for (int i = 0; i < 20; ++i) {
        const Vector3d p_body = RandomVector(&rng, 5.0);
        const Vector3d mu = R * p_body + PosePosition(pose_[k].data()) + RandomVector(&rng, 0.05);
        terms.push_back(GicpTerm::Create(p_body, RandomCovariance(&rng, 1e-3, 1e-2), mu,
                                         RandomCovariance(&rng, 1e-3, 1e-2), R));
      }
      gicp_.push_back(std::make_unique<GicpBatchFactor>(terms));
    }
    // Move the states off the measurements so that every residual is non-zero.
    for (int k = 0; k < 3; ++k) {
      Eigen::VectorXd d(6);
      d << RandomVector(&rng, 0.05), RandomVector(&rng, 0.01);
      manifold_.Plus(pose_[k].data(), d.data(), pose_[k].data());
      for (int i = 0; i < 3; ++i) sb_[k][i] += 0.05 * (i + 1);
    }
  }

  // Adds the factors (all, or only those not touching state 0) to `problem`.
  void AddFactors(ceres::Problem* problem, bool with_state0) {
    for (int k = with_state0 ? 0 : 1; k < 2; ++k) {
      problem->AddResidualBlock(imu_[k].get(), nullptr, pose_[k].data(), sb_[k].data(),
                                pose_[k + 1].data(), sb_[k + 1].data());
    }
    for (int k = with_state0 ? 0 : 1; k < 3; ++k) {
      problem->AddResidualBlock(gicp_[k].get(), &huber_, pose_[k].data());
    }
    for (int k = with_state0 ? 0 : 1; k < 3; ++k) problem->SetManifold(pose_[k].data(), &manifold_);
  }

  std::unique_ptr<MarginalizationFactor> MarginalizeState0() {
    MarginalizationInfo info;
    info.SetManifold(pose_[0].data(), &manifold_);
    info.SetManifold(pose_[1].data(), &manifold_);
    info.AddResidualBlock(imu_[0].get(), nullptr,
                          {pose_[0].data(), sb_[0].data(), pose_[1].data(), sb_[1].data()}, {0, 1});
    info.AddResidualBlock(gicp_[0].get(), &huber_, {pose_[0].data()}, {0});
    return info.Marginalize();
  }

  static ceres::Problem::Options NotOwning() {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }

  testing::Motion motion_;
  PoseManifold manifold_;
  ceres::HuberLoss huber_{2.0};
  std::vector<double> pose_[3], sb_[3];
  std::vector<std::unique_ptr<ImuFactor>> imu_;
  std::vector<std::unique_ptr<GicpBatchFactor>> gicp_;
};

TEST_F(WindowTest, PriorPlusRemainingEqualsSchurComplementOfTheFullProblem) {
  ceres::Problem full(NotOwning());
  AddFactors(&full, true);
  MatrixXd H;
  VectorXd g;
  Linearise(&full,
            {pose_[0].data(), sb_[0].data(), pose_[1].data(), sb_[1].data(), pose_[2].data(),
             sb_[2].data()},
            &H, &g);
  const int m = 15, k = 30;
  const MatrixXd Hmm_inv = H.topLeftCorner(m, m).inverse();
  const MatrixXd H_schur =
      H.bottomRightCorner(k, k) - H.bottomLeftCorner(k, m) * Hmm_inv * H.topRightCorner(m, k);
  const VectorXd g_schur = g.tail(k) - H.bottomLeftCorner(k, m) * Hmm_inv * g.head(m);

  const auto prior = MarginalizeState0();
  ASSERT_EQ(prior->parameter_blocks(), (std::vector<double*>{pose_[1].data(), sb_[1].data()}));
  ceres::Problem reduced(NotOwning());
  AddFactors(&reduced, false);
  reduced.AddResidualBlock(prior.get(), nullptr, prior->parameter_blocks());
  MatrixXd H_red;
  VectorXd g_red;
  Linearise(&reduced, {pose_[1].data(), sb_[1].data(), pose_[2].data(), sb_[2].data()}, &H_red,
            &g_red);
  EXPECT_LT((H_red - H_schur).norm(), 1e-8 * H_schur.norm());
  EXPECT_LT((g_red - g_schur).norm(), 1e-8 * g_schur.norm());
}

TEST_F(WindowTest, SolvingWithThePriorReturnsTheFullSolution) {
  ceres::Solver::Options options;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Problem full(NotOwning());
  AddFactors(&full, true);
  ceres::Solve(options, &full, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable());
  std::vector<double> solution[4] = {pose_[1], sb_[1], pose_[2], sb_[2]};

  // Linearised at the optimum, the prior keeps the optimum stationary: perturb and re-solve.
  const auto prior = MarginalizeState0();
  for (int k = 1; k < 3; ++k) {
    pose_[k][0] += 0.1;
    pose_[k][4] += 0.02;
    sb_[k][1] -= 0.1;
  }
  ceres::Problem reduced(NotOwning());
  AddFactors(&reduced, false);
  reduced.AddResidualBlock(prior.get(), nullptr, prior->parameter_blocks());
  ceres::Solve(options, &reduced, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable());
  const std::vector<double>* result[4] = {&pose_[1], &sb_[1], &pose_[2], &sb_[2]};
  for (int b = 0; b < 4; ++b) {
    for (size_t i = 0; i < solution[b].size(); ++i) {
      EXPECT_NEAR((*result[b])[i], solution[b][i], 1e-6) << "block " << b << " entry " << i;
    }
  }
}

TEST_F(WindowTest, PriorJacobianMatchesNumericAwayFromTheLinearisationPoint) {
  const auto prior = MarginalizeState0();
  std::mt19937 rng(23);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> pose = pose_[1], sb = sb_[1];
    Eigen::VectorXd d(6);
    d << RandomVector(&rng, 0.5), RandomVector(&rng, 0.5);
    manifold_.Plus(pose.data(), d.data(), pose.data());
    for (double& v : sb) v += 0.1;
    const auto report = testing::CheckJacobians(*prior, {&manifold_, nullptr}, {pose, sb});
    ASSERT_TRUE(report.evaluated);
    EXPECT_LT(report.max_relative_error, 1e-6) << report.log;
  }
}

TEST(MarginalizationTest, LinearProblemGivesTheSameKeptSolution) {
  std::mt19937 rng(31);
  std::normal_distribution<double> n(0.0, 1.0);
  auto random_matrix = [&]() {
    Eigen::Matrix3d A;
    for (int i = 0; i < 9; ++i) A(i / 3, i % 3) = n(rng);
    return A;
  };
  std::vector<std::unique_ptr<LinearFactor>> f;
  const Eigen::Matrix3d B1 = random_matrix(), B2 = random_matrix(), B3 = random_matrix();
  f.push_back(
      std::make_unique<LinearFactor>(random_matrix(), nullptr, RandomVector(&rng, 1)));      // a
  f.push_back(std::make_unique<LinearFactor>(random_matrix(), &B1, RandomVector(&rng, 1)));  // a b
  f.push_back(std::make_unique<LinearFactor>(random_matrix(), &B2, RandomVector(&rng, 1)));  // a c
  f.push_back(std::make_unique<LinearFactor>(random_matrix(), &B3, RandomVector(&rng, 1)));  // b c
  f.push_back(
      std::make_unique<LinearFactor>(random_matrix(), nullptr, RandomVector(&rng, 1)));  // c
  double a[3] = {0.3, -0.2, 0.1}, b[3] = {1, 2, 3}, c[3] = {-1, 0, 1};
  const std::vector<std::vector<double*>> blocks = {{a}, {a, b}, {a, c}, {b, c}, {c}};

  ceres::Problem::Options own;
  own.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Solver::Options options;
  options.function_tolerance = options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  double fa[3], fb[3], fc[3];
  std::copy(a, a + 3, fa), std::copy(b, b + 3, fb), std::copy(c, c + 3, fc);
  {
    ceres::Problem full(own);
    const std::vector<std::vector<double*>> fblocks = {{fa}, {fa, fb}, {fa, fc}, {fb, fc}, {fc}};
    for (int i = 0; i < 5; ++i) full.AddResidualBlock(f[i].get(), nullptr, fblocks[i]);
    ceres::Solve(options, &full, &summary);
  }
  MarginalizationInfo info;
  for (int i = 0; i < 3; ++i) info.AddResidualBlock(f[i].get(), nullptr, blocks[i], {0});
  const auto prior = info.Marginalize();  // linearised at the initial, non-optimal values
  ceres::Problem::Options own_prior = own;
  ceres::Problem reduced(own_prior);
  for (int i = 3; i < 5; ++i) reduced.AddResidualBlock(f[i].get(), nullptr, blocks[i]);
  reduced.AddResidualBlock(prior.get(), nullptr, prior->parameter_blocks());
  ceres::Solve(options, &reduced, &summary);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b[i], fb[i], 1e-8);
    EXPECT_NEAR(c[i], fc[i], 1e-8);
  }
}

TEST(MarginalizationTest, RankDeficientDroppedBlockGivesAFinitePrior) {
  // The dropped block `a` is seen only along x: H_mm is singular, the pseudo-inverse copes.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  A(0, 0) = 1.0;
  const Eigen::Matrix3d B = Eigen::Matrix3d::Identity();
  LinearFactor f(A, &B, Vector3d(1, 2, 3));
  double a[3] = {0, 0, 0}, b[3] = {0, 0, 0};
  MarginalizationInfo info;
  info.AddResidualBlock(&f, nullptr, {a, b}, {0});
  const auto prior = info.Marginalize();
  EXPECT_TRUE(prior->jacobian().allFinite());
  EXPECT_TRUE(prior->residual().allFinite());
  // x of b is explained by a and carries no information; y and z keep theirs.
  const MatrixXd H = prior->Hessian();
  EXPECT_NEAR(H(0, 0), 0.0, 1e-9);
  EXPECT_NEAR(H(1, 1), 1.0, 1e-9);
  EXPECT_NEAR(H(2, 2), 1.0, 1e-9);
}

TEST(MarginalizationTest, RejectsBadUse) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  LinearFactor f(I, &I, Vector3d::Zero());
  double a[3] = {0, 0, 0}, b[3] = {0, 0, 0};
  PoseManifold pose_manifold;
  {
    MarginalizationInfo info;
    EXPECT_THROW(info.Marginalize(), std::runtime_error);
    EXPECT_THROW(info.AddResidualBlock(&f, nullptr, {a, b}, {2}), std::invalid_argument);
    EXPECT_THROW(info.AddResidualBlock(&f, nullptr, {a}, {0}), std::invalid_argument);
    info.AddResidualBlock(&f, nullptr, {a, b}, {0, 1});
    EXPECT_THROW(info.Marginalize(), std::runtime_error);  // nothing kept
    EXPECT_THROW(info.SetManifold(a, nullptr), std::invalid_argument);
  }
  {
    MarginalizationInfo info;
    info.SetManifold(a, &pose_manifold);  // a 7-manifold on a 3-block
    EXPECT_THROW(info.AddResidualBlock(&f, nullptr, {a, b}, {0}), std::invalid_argument);
  }
  EXPECT_THROW(MarginalizationFactor({}, MatrixXd(), VectorXd()), std::invalid_argument);
  KeptBlock kept{b, 3, 3, nullptr, {0, 0, 0}};
  EXPECT_THROW(MarginalizationFactor({kept}, MatrixXd::Zero(3, 4), VectorXd::Zero(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace ealio::factors
