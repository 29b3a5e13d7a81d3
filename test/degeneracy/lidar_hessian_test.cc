// factors/lidar_hessian.h: the H read off Ceres (both paths) equals sum J^T J assembled from
// numeric tangent Jacobians, applies the manifold and the loss as documented, and reads e_theta.
#include "factors/lidar_hessian.h"

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/ceres.h>
#include <ceres/numeric_diff_cost_function.h>
#include <ceres/product_manifold.h>
#include <ceres/rotation.h>
#include <gtest/gtest.h>

#include "core/pose.h"
#include "core/so3.h"
#include "factors/angle_factor.h"
#include "factors/gicp_factor.h"
#include "factors/point_to_plane_factor.h"
#include "factors/pose_manifold.h"
#include "test/degeneracy/scenes.h"

namespace ealio::factors {
namespace {

using Hessian6 = Eigen::Matrix<double, 6, 6>;
using degeneracy::testing::Scene;

double RelativeError(const Hessian6& a, const Hessian6& b) { return (a - b).norm() / b.norm(); }

// r = R p + t - x: a residual over a landmark x (first block) and the pose (second block), to
// check that only the pose's columns are taken. Tangent Jacobian [I, -R [p]x].
class LandmarkCost final : public ceres::SizedCostFunction<3, 3, kPoseSize> {
 public:
  explicit LandmarkCost(const Eigen::Vector3d& p_body) : p_(p_body) {}
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Eigen::Matrix3d R = PoseRotation(x[1]).normalized().toRotationMatrix();
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = R * p_ + PosePosition(x[1]) - Eigen::Map<const Eigen::Vector3d>(x[0]);
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J_landmark(jacobians[0]);
      J_landmark = -Eigen::Matrix3d::Identity();
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>> J(jacobians[1]);
      J.setZero();
      J.block<3, 3>(0, kPos) = Eigen::Matrix3d::Identity();
      J.block<3, 3>(0, kRot) = -R * so3::Hat(p_);
    }
    return true;
  }

 private:
  Eigen::Vector3d p_;
};

// The residual of a pose-only cost as a function of the tangent step at x, for Ceres' numeric
// differentiation: the reference Jacobian, independent of the factors' analytic ones.
struct TangentResidual {
  bool operator()(const double* delta, double* residuals) const {
    double moved[kPoseSize];
    PoseManifold().Plus(x, delta, moved);
    const double* params[] = {moved};
    return cost->Evaluate(params, residuals, nullptr);
  }
  const ceres::CostFunction* cost;
  const double* x;
};

// A window-like problem on the room scene: per-point and batched point-to-plane factors, angle
// factors, GICP factors and a landmark cost, at a pose slightly off the truth.
struct Fixture {
  explicit Fixture(double loss_scale = 0.0) {
    const Scene room = degeneracy::testing::ClosedRoom(400);
    const Eigen::Quaterniond q_true(room.R_world_imu);
    SetPose(room.t_world_imu + Eigen::Vector3d(0.05, -0.03, 0.02),
            q_true * so3::ExpQuat(Eigen::Vector3d(0.01, 0.02, -0.015)), pose);
    problem.AddParameterBlock(pose, kPoseSize, new PoseManifold());
    std::vector<PointToPlaneTerm> batch;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 0.05);
    for (size_t i = 0; i < room.points.size(); ++i) {
      const degeneracy::testing::PlanePoint& pt = room.points[i];
      const PointToPlaneTerm term =
          PointToPlaneTerm::Create(room.Body(pt), pt.normal_world, pt.p_world);
      if (i < 100) {
        blocks.point_to_plane.push_back(
            problem.AddResidualBlock(new PointToPlaneFactor(term), MakeLoss(loss_scale), pose));
      } else {
        batch.push_back(term);
      }
      if (i % 4 == 0) {
        AngleObservation obs;
        obs.direction_body = room.R_world_imu.transpose() * pt.normal_world +
                             Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        obs.normal_map = pt.normal_world;
        blocks.angle.push_back(problem.AddResidualBlock(CreateAngleFactor(obs, room.R_world_imu),
                                                        MakeLoss(loss_scale), pose));
        angle_observations.push_back(obs);
      }
      if (i % 10 == 0) {
        const Eigen::Matrix3d cov = 0.01 * Eigen::Matrix3d::Identity();
        blocks.gicp.push_back(problem.AddResidualBlock(
            new GicpFactor(GicpTerm::Create(room.Body(pt), cov, pt.p_world, cov, room.R_world_imu)),
            MakeLoss(loss_scale), pose));
      }
    }
    blocks.point_to_plane.push_back(
        problem.AddResidualBlock(new PointToPlaneBatchFactor(batch), MakeLoss(loss_scale), pose));
    landmark = room.points[0].p_world + Eigen::Vector3d(0.1, 0.0, 0.0);
    landmark_block = problem.AddResidualBlock(new LandmarkCost(room.Body(room.points[0])),
                                              MakeLoss(loss_scale), landmark.data(), pose);
  }

  static ceres::LossFunction* MakeLoss(double scale) {
    return scale > 0.0 ? new ceres::CauchyLoss(scale) : nullptr;
  }

  std::vector<ceres::ResidualBlockId> All() const {
    std::vector<ceres::ResidualBlockId> ids = blocks.point_to_plane;
    ids.insert(ids.end(), blocks.angle.begin(), blocks.angle.end());
    ids.insert(ids.end(), blocks.gicp.begin(), blocks.gicp.end());
    return ids;
  }

  // sum J^T J over pose-only blocks, J from NumericDiffCostFunction on TangentResidual; loss
  // reweighting by sqrt(rho') (Cauchy's rho'' < 0 everywhere, so Ceres uses exactly that).
  Hessian6 NumericHessian(const std::vector<ceres::ResidualBlockId>& ids, bool with_loss) const {
    Hessian6 H = Hessian6::Zero();
    for (ceres::ResidualBlockId id : ids) {
      const ceres::CostFunction* cost = problem.GetCostFunctionForResidualBlock(id);
      const int m = cost->num_residuals();
      ceres::NumericDiffCostFunction<TangentResidual, ceres::CENTRAL, ceres::DYNAMIC, 6> numeric(
          new TangentResidual{cost, pose}, ceres::TAKE_OWNERSHIP, m);
      const double zero[6] = {0, 0, 0, 0, 0, 0};
      const double* params[] = {zero};
      Eigen::VectorXd r(m);
      Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> J(m, 6);
      double* jac[] = {J.data()};
      EXPECT_TRUE(numeric.Evaluate(params, r.data(), jac));
      const ceres::LossFunction* loss = problem.GetLossFunctionForResidualBlock(id);
      double weight = 1.0;
      if (with_loss && loss != nullptr) {
        double rho[3];
        loss->Evaluate(r.squaredNorm(), rho);
        EXPECT_LE(rho[2], 0.0);
        weight = rho[1];
      }
      H += weight * J.transpose() * J;
    }
    return H;
  }

  ceres::Problem problem;
  double pose[kPoseSize];
  Eigen::Vector3d landmark;
  LidarResidualBlocks blocks;
  std::vector<AngleObservation> angle_observations;
  ceres::ResidualBlockId landmark_block = nullptr;
};

TEST(LidarHessian, BothPathsEqualSumJtJOfNumericTangentJacobians) {
  Fixture f;
  const std::vector<ceres::ResidualBlockId> ids = f.All();
  const Hessian6 reference = f.NumericHessian(ids, false);
  EXPECT_LT(RelativeError(HessianByDirectEvaluation(f.problem, f.pose, ids, true), reference),
            1e-7);
  EXPECT_LT(RelativeError(HessianByProblemEvaluate(f.problem, f.pose, ids, true), reference), 1e-7);
}

TEST(LidarHessian, LossIsAppliedAsCeresDoesOrLeftOut) {
  Fixture f(0.02);  // Cauchy at 2 cm: the perturbed pose puts many blocks beyond it
  const std::vector<ceres::ResidualBlockId> ids = f.All();
  const Hessian6 plain = f.NumericHessian(ids, false);
  const Hessian6 weighted = f.NumericHessian(ids, true);
  ASSERT_GT(RelativeError(weighted, plain), 0.1);
  for (bool loss : {false, true}) {
    const Hessian6& expected = loss ? weighted : plain;
    EXPECT_LT(RelativeError(HessianByDirectEvaluation(f.problem, f.pose, ids, loss), expected),
              1e-7);
    EXPECT_LT(RelativeError(HessianByProblemEvaluate(f.problem, f.pose, ids, loss), expected),
              1e-7);
  }
}

// Only the pose's columns count: the landmark block contributes [I, -R[p]x]^T [I, -R[p]x].
TEST(LidarHessian, TakesOnlyThePoseColumnsOfMultiBlockResiduals) {
  Fixture f;
  const std::vector<ceres::ResidualBlockId> ids = {f.landmark_block};
  const Hessian6 direct = HessianByDirectEvaluation(f.problem, f.pose, ids, false);
  const Hessian6 evaluated = HessianByProblemEvaluate(f.problem, f.pose, ids, false);
  const Eigen::Matrix3d R = PoseRotation(f.pose).toRotationMatrix();
  const Scene room = degeneracy::testing::ClosedRoom(400);
  Eigen::Matrix<double, 3, 6> J;
  J << Eigen::Matrix3d::Identity(), -R * so3::Hat(room.Body(room.points[0]));
  EXPECT_LT(RelativeError(direct, J.transpose() * J), 1e-12);
  EXPECT_LT(RelativeError(evaluated, J.transpose() * J), 1e-12);
}

// Ceres applies the pose manifold's PlusJacobian; a cost with ambient quaternion Jacobians
// under a standard quaternion manifold gives the same H on both paths, 6 columns wide.
struct AmbientPointToPlane {
  template <typename T>
  bool operator()(const T* pose, T* r) const {
    const Eigen::Quaternion<T> q(pose[6], pose[3], pose[4], pose[5]);
    const Eigen::Matrix<T, 3, 1> p = q * p_body.cast<T>();
    r[0] =
        normal.cast<T>().dot(p + Eigen::Map<const Eigen::Matrix<T, 3, 1>>(pose) - point.cast<T>());
    return true;
  }
  Eigen::Vector3d p_body, normal, point;
};

TEST(LidarHessian, AppliesAGeneralManifoldsPlusJacobian) {
  const Scene room = degeneracy::testing::ClosedRoom(100);
  ceres::Problem problem;
  double pose[kPoseSize];
  SetPose(room.t_world_imu, Eigen::Quaterniond(room.R_world_imu), pose);
  using QuaternionPose =
      ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>;
  problem.AddParameterBlock(pose, kPoseSize, new QuaternionPose());
  std::vector<ceres::ResidualBlockId> ids;
  for (const auto& pt : room.points) {
    ids.push_back(problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<AmbientPointToPlane, 1, 7>(
            new AmbientPointToPlane{room.Body(pt), pt.normal_world, pt.p_world}),
        nullptr, pose));
  }
  const Hessian6 direct = HessianByDirectEvaluation(problem, pose, ids, true);
  EXPECT_GT(direct.norm(), 1.0);
  EXPECT_LT(RelativeError(HessianByProblemEvaluate(problem, pose, ids, true), direct), 1e-12);
}

// A plain 6-double pose block (no manifold): the Jacobian already has 6 columns.
struct SixDofPointToPlane {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    T rotated[3];
    const T p[3] = {T(p_body.x()), T(p_body.y()), T(p_body.z())};
    ceres::AngleAxisRotatePoint(x + 3, p, rotated);
    r[0] = T(0.0);
    for (int i = 0; i < 3; ++i) r[0] += T(normal(i)) * (rotated[i] + x[i] - T(point(i)));
    return true;
  }
  Eigen::Vector3d p_body, normal, point;
};

TEST(LidarHessian, AcceptsASixDoublePoseWithoutManifold) {
  const Scene room = degeneracy::testing::ClosedRoom(100);
  ceres::Problem problem;
  Eigen::Matrix<double, 6, 1> pose;
  pose << room.t_world_imu, so3::Log(room.R_world_imu);
  std::vector<ceres::ResidualBlockId> ids;
  for (const auto& pt : room.points) {
    ids.push_back(problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<SixDofPointToPlane, 1, 6>(
            new SixDofPointToPlane{room.Body(pt), pt.normal_world, pt.p_world}),
        nullptr, pose.data()));
  }
  const Hessian6 direct = HessianByDirectEvaluation(problem, pose.data(), ids, true);
  const double trace_tt = direct.block<3, 3>(kPos, kPos).trace();  // sum |n|^2
  EXPECT_NEAR(trace_tt, static_cast<double>(ids.size()), 1e-9);
  EXPECT_LT(RelativeError(HessianByProblemEvaluate(problem, pose.data(), ids, true), direct),
            1e-12);
}

TEST(LidarHessian, ComputeChoosesResidualTypes) {
  Fixture f;
  LidarHessianOptions options;
  const LidarHessian def = ComputeLidarHessian(f.problem, f.pose, f.blocks, options);
  std::vector<ceres::ResidualBlockId> paper = f.blocks.point_to_plane;
  paper.insert(paper.end(), f.blocks.angle.begin(), f.blocks.angle.end());
  EXPECT_LT(RelativeError(def.hessian, f.NumericHessian(paper, false)), 1e-7);
  EXPECT_EQ(def.num_residual_blocks, static_cast<int>(paper.size()));
  options.use_gicp = true;
  options.method = HessianMethod::kProblemEvaluate;
  const LidarHessian all = ComputeLidarHessian(f.problem, f.pose, f.blocks, options);
  EXPECT_LT(RelativeError(all.hessian, f.NumericHessian(f.All(), false)), 1e-7);
  options.use_point_to_plane = options.use_angle = options.use_gicp = false;
  const LidarHessian none = ComputeLidarHessian(f.problem, f.pose, f.blocks, options);
  EXPECT_EQ(none.hessian, Hessian6::Zero());  // not "all blocks", as an empty Evaluate would
  EXPECT_TRUE(none.mean_angle_residual.has_value());  // e_theta is still read
}

// Eq. (13) against e_theta = 1 - u . d2 computed by hand, per point and batched, dot and cross.
TEST(LidarHessian, MeanAngleResidualIsEq13) {
  Fixture f;
  const Eigen::Matrix3d R = PoseRotation(f.pose).toRotationMatrix();
  double expected = 0.0;
  for (const AngleObservation& obs : f.angle_observations) {
    const Eigen::Vector3d u = (R * obs.direction_body).normalized();
    expected += 1.0 - std::abs(u.dot(obs.normal_map.normalized()));
  }
  expected /= f.angle_observations.size();
  ASSERT_GT(expected, 1e-4);
  const LidarHessian h = ComputeLidarHessian(f.problem, f.pose, f.blocks);
  ASSERT_TRUE(h.mean_angle_residual.has_value());
  EXPECT_NEAR(*h.mean_angle_residual, expected, 1e-12);
  EXPECT_EQ(h.num_angle_residuals, static_cast<int>(f.angle_observations.size()));

  ceres::Problem other;
  other.AddParameterBlock(f.pose, kPoseSize, new PoseManifold());
  AngleParams cross;
  cross.type = AngleResidualType::kCross;
  cross.weight = 2.0;
  const std::vector<ceres::ResidualBlockId> batched = {
      other.AddResidualBlock(CreateAngleBatchFactor(f.angle_observations, R), nullptr, f.pose)};
  const std::vector<ceres::ResidualBlockId> crossed = {other.AddResidualBlock(
      CreateAngleBatchFactor(f.angle_observations, R, cross), nullptr, f.pose)};
  const AngleResidualMean b = MeanAngleResidual(other, batched);
  EXPECT_NEAR(b.mean, expected, 1e-12);
  EXPECT_EQ(b.count, static_cast<int>(f.angle_observations.size()));
  EXPECT_NEAR(MeanAngleResidual(other, crossed, AngleResidualLayout::kCross, 2.0).mean, expected,
              1e-9);
  EXPECT_EQ(MeanAngleResidual(other, {}).count, 0);
}

TEST(LidarHessian, RejectsBadInput) {
  Fixture f;
  double stranger[kPoseSize] = {0, 0, 0, 0, 0, 0, 1};
  EXPECT_THROW(HessianByDirectEvaluation(f.problem, stranger, f.All(), true), LidarHessianError);
  EXPECT_THROW(HessianByProblemEvaluate(f.problem, stranger, f.All(), true), LidarHessianError);
  // A 7-double pose without a manifold has tangent size 7.
  ceres::Problem raw;
  double pose[kPoseSize] = {0, 0, 0, 0, 0, 0, 1};
  raw.AddParameterBlock(pose, kPoseSize);
  EXPECT_THROW(HessianByDirectEvaluation(raw, pose, {}, true), LidarHessianError);
  // A 1-residual block cannot hold cross-layout triplets; a zero angle weight is rejected.
  EXPECT_THROW(
      MeanAngleResidual(f.problem, {f.blocks.point_to_plane[0]}, AngleResidualLayout::kCross),
      LidarHessianError);
  EXPECT_THROW(MeanAngleResidual(f.problem, f.blocks.angle, AngleResidualLayout::kDot, 0.0),
               LidarHessianError);
}

}  // namespace
}  // namespace ealio::factors
