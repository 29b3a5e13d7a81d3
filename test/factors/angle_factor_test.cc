// The angle residual (paper Sec. III-B): values, sign handling, degenerate inputs and the
// Jacobians of both variants near alignment.
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "factor_test_utils.h"
#include "factors/angle_factor.h"
#include "factors/pose_manifold.h"

namespace ealio::factors {
namespace {

using testing::CheckJacobians;
using testing::RandomPose;
using testing::RandomUnit;

AngleParams Params(AngleResidualType type) {
  AngleParams p;
  p.type = type;
  return p;
}

std::vector<double> Evaluate(const ceres::CostFunction& f, const std::vector<double>& pose,
                             std::vector<double>* jacobian = nullptr) {
  std::vector<double> r(f.num_residuals());
  const double* params[] = {pose.data()};
  if (jacobian == nullptr) {
    EXPECT_TRUE(f.Evaluate(params, r.data(), nullptr));
    return r;
  }
  jacobian->assign(f.num_residuals() * kPoseSize, 0.0);
  double* jacs[] = {jacobian->data()};
  EXPECT_TRUE(f.Evaluate(params, r.data(), jacs));
  return r;
}

class AngleVariantTest : public ::testing::TestWithParam<AngleResidualType> {
 protected:
  // An observation whose rotated direction makes `angle` with the map normal at `pose`.
  AngleObservation ObservationAt(const std::vector<double>& pose, double angle, double scale,
                                 std::mt19937* rng) const {
    const Eigen::Vector3d d2 = RandomUnit(rng);
    const Eigen::Vector3d axis = d2.cross(RandomUnit(rng)).normalized();
    const Eigen::Vector3d u = so3::Exp(angle * axis) * d2;
    const Eigen::Matrix3d R = PoseRotation(pose.data()).toRotationMatrix();
    return {scale * (R.transpose() * u), d2};
  }
  PoseManifold manifold_;
};

TEST_P(AngleVariantTest, ResidualMeasuresTheAngle) {
  std::mt19937 rng(1);
  const std::vector<double> pose = RandomPose(&rng);
  const double angle = 30.0 * M_PI / 180.0;
  AngleParams params = Params(GetParam());
  params.weight = 2.0;
  const std::unique_ptr<ceres::CostFunction> f(CreateAngleFactor(
      ObservationAt(pose, angle, 3.0, &rng), PoseRotation(pose.data()).toRotationMatrix(), params));
  const std::vector<double> r = Evaluate(*f, pose);
  if (GetParam() == AngleResidualType::kPaperDot) {
    ASSERT_EQ(r.size(), 1u);
    EXPECT_NEAR(r[0], 2.0 * (1.0 - std::cos(angle)), 1e-12);
  } else {
    ASSERT_EQ(r.size(), 3u);
    EXPECT_NEAR(Eigen::Vector3d(r[0], r[1], r[2]).norm(), 2.0 * std::sin(angle), 1e-12);
  }
}

TEST_P(AngleVariantTest, TranslationDoesNotChangeTheResidual) {
  std::mt19937 rng(2);
  std::vector<double> pose = RandomPose(&rng);
  const std::unique_ptr<ceres::CostFunction> f(
      CreateAngleFactor(ObservationAt(pose, 0.4, 1.0, &rng),
                        PoseRotation(pose.data()).toRotationMatrix(), Params(GetParam())));
  const std::vector<double> r0 = Evaluate(*f, pose);
  pose[0] += 5.0;
  pose[2] -= 3.0;
  const std::vector<double> r1 = Evaluate(*f, pose);
  for (size_t i = 0; i < r0.size(); ++i) EXPECT_DOUBLE_EQ(r0[i], r1[i]);
}

TEST_P(AngleVariantTest, FlippedMapNormalGivesTheSameResidual) {
  std::mt19937 rng(3);
  const std::vector<double> pose = RandomPose(&rng);
  AngleObservation obs = ObservationAt(pose, 0.2, 1.0, &rng);
  const Eigen::Matrix3d R = PoseRotation(pose.data()).toRotationMatrix();
  const std::unique_ptr<ceres::CostFunction> f(CreateAngleFactor(obs, R, Params(GetParam())));
  obs.normal_map = -obs.normal_map;
  const std::unique_ptr<ceres::CostFunction> g(CreateAngleFactor(obs, R, Params(GetParam())));
  std::vector<double> Jf, Jg;
  const std::vector<double> rf = Evaluate(*f, pose, &Jf), rg = Evaluate(*g, pose, &Jg);
  for (size_t i = 0; i < rf.size(); ++i) EXPECT_DOUBLE_EQ(rf[i], rg[i]);
  for (size_t i = 0; i < Jf.size(); ++i) EXPECT_DOUBLE_EQ(Jf[i], Jg[i]);
  if (GetParam() == AngleResidualType::kPaperDot) {
    EXPECT_LT(rf[0], 0.1);  // the near sign was chosen
  }
}

// Nearly parallel normals and tiny (but accepted) directions, at 100 random poses each.
TEST_P(AngleVariantTest, JacobianMatchesNumericNearDegenerateInputs) {
  std::mt19937 rng(4);
  for (const double angle : {1e-3, 1e-2}) {
    for (const double scale : {1e-5, 1.0, 50.0}) {
      for (int trial = 0; trial < 100; ++trial) {
        const std::vector<double> pose = RandomPose(&rng);
        const std::unique_ptr<ceres::CostFunction> f(
            CreateAngleFactor(ObservationAt(pose, angle, scale, &rng),
                              PoseRotation(pose.data()).toRotationMatrix(), Params(GetParam())));
        const auto report = CheckJacobians(*f, {&manifold_}, {pose});
        ASSERT_TRUE(report.evaluated);
        EXPECT_LT(report.max_relative_error, 1e-6)
            << "angle " << angle << " scale " << scale << "\n"
            << report.log;
      }
    }
  }
}

TEST_P(AngleVariantTest, DirectionScaleDoesNotMatter) {
  std::mt19937 rng(5);
  const std::vector<double> pose = RandomPose(&rng);
  AngleObservation obs = ObservationAt(pose, 0.3, 1.0, &rng);
  const Eigen::Matrix3d R = PoseRotation(pose.data()).toRotationMatrix();
  const std::unique_ptr<ceres::CostFunction> f(CreateAngleFactor(obs, R, Params(GetParam())));
  obs.direction_body *= 1e-5;
  const std::unique_ptr<ceres::CostFunction> g(CreateAngleFactor(obs, R, Params(GetParam())));
  std::vector<double> Jf, Jg;
  const std::vector<double> rf = Evaluate(*f, pose, &Jf), rg = Evaluate(*g, pose, &Jg);
  for (size_t i = 0; i < rf.size(); ++i) EXPECT_NEAR(rf[i], rg[i], 1e-12);
  for (size_t i = 0; i < Jf.size(); ++i) EXPECT_NEAR(Jf[i], Jg[i], 1e-10);
}

TEST_P(AngleVariantTest, RejectsBadInput) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const AngleParams p = Params(GetParam());
  EXPECT_THROW(CreateAngleFactor({1e-7 * z, z}, I, p), std::invalid_argument);  // |dq| too small
  EXPECT_THROW(CreateAngleFactor({Eigen::Vector3d::Zero(), z}, I, p), std::invalid_argument);
  EXPECT_THROW(CreateAngleFactor({z, Eigen::Vector3d::Zero()}, I, p), std::invalid_argument);
  EXPECT_THROW(CreateAngleFactor({z * std::nan(""), z}, I, p), std::invalid_argument);
  AngleParams negative = p;
  negative.weight = -1.0;
  EXPECT_THROW(CreateAngleFactor({z, z}, I, negative), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Variants, AngleVariantTest,
                         ::testing::Values(AngleResidualType::kPaperDot, AngleResidualType::kCross),
                         [](const ::testing::TestParamInfo<AngleResidualType>& info) {
                           return info.param == AngleResidualType::kPaperDot ? "PaperDot" : "Cross";
                         });

// At alignment the paper's residual has a zero gradient; the cross variant keeps rank 2.
TEST(AngleFactorTest, GradientAtAlignmentVanishesOnlyForTheDotVariant) {
  std::mt19937 rng(6);
  const std::vector<double> pose = RandomPose(&rng);
  const Eigen::Matrix3d R = PoseRotation(pose.data()).toRotationMatrix();
  const Eigen::Vector3d d2 = RandomUnit(&rng);
  const AngleObservation obs{R.transpose() * d2, d2};
  const std::unique_ptr<ceres::CostFunction> dot(
      CreateAngleFactor(obs, R, Params(AngleResidualType::kPaperDot)));
  const std::unique_ptr<ceres::CostFunction> cross(
      CreateAngleFactor(obs, R, Params(AngleResidualType::kCross)));
  std::vector<double> Jd, Jc;
  EXPECT_NEAR(Evaluate(*dot, pose, &Jd)[0], 0.0, 1e-15);
  Evaluate(*cross, pose, &Jc);
  EXPECT_LT(Eigen::Map<Eigen::VectorXd>(Jd.data(), 7).norm(), 1e-12);
  const Eigen::Matrix<double, 3, 7, Eigen::RowMajor> J(Jc.data());
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(J.block<3, 3>(0, kRot));
  EXPECT_NEAR(svd.singularValues()[0], 1.0, 1e-12);
  EXPECT_NEAR(svd.singularValues()[1], 1.0, 1e-12);
  EXPECT_NEAR(svd.singularValues()[2], 0.0, 1e-12);  // rotation about the normal is free
}

}  // namespace
}  // namespace ealio::factors
