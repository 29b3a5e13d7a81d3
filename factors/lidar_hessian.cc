#include "factors/lidar_hessian.h"

#include <algorithm>
#include <cmath>

#include <ceres/cost_function.h>
#include <ceres/crs_matrix.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>

namespace ealio::factors {
namespace {

using Hessian6 = Eigen::Matrix<double, 6, 6>;
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using TangentJacobian = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

constexpr int kTangent = 6;

// The ambient-to-tangent map of the pose block: PlusJacobian of its manifold at the current
// value (ambient x 6), or the identity for a plain 6-double block.
RowMajorMatrix PosePlusJacobian(const ceres::Problem& problem, const double* pose) {
  if (!problem.HasParameterBlock(pose)) {
    throw LidarHessianError("the pose block is not a parameter block of the problem");
  }
  const int ambient = problem.ParameterBlockSize(pose);
  const int tangent = problem.ParameterBlockTangentSize(pose);
  if (tangent != kTangent) {
    throw LidarHessianError("the pose block has tangent size " + std::to_string(tangent) +
                            ", expected 6 ([dp, dtheta])");
  }
  RowMajorMatrix plus = RowMajorMatrix::Identity(ambient, kTangent);
  if (const ceres::Manifold* manifold = problem.GetManifold(pose)) {
    if (!manifold->PlusJacobian(pose, plus.data())) {
      throw LidarHessianError("the pose manifold's PlusJacobian failed");
    }
  }
  return plus;
}

// Reweights the residual's Jacobian by the loss as Ceres' solver does (internal Corrector):
// J <- sqrt(rho') (I - alpha r r^T / |r|^2) J, alpha from the Triggs correction where rho'' > 0,
// and alpha = 0 (plain sqrt(rho') scaling) where rho'' <= 0 or r = 0.
void ApplyLoss(const ceres::LossFunction& loss, const Eigen::VectorXd& r, TangentJacobian* J) {
  const double sq_norm = r.squaredNorm();
  double rho[3];
  loss.Evaluate(sq_norm, rho);
  const double sqrt_rho1 = std::sqrt(rho[1]);
  if (sq_norm == 0.0 || rho[2] <= 0.0) {
    *J *= sqrt_rho1;
    return;
  }
  const double alpha = 1.0 - std::sqrt(1.0 + 2.0 * sq_norm * rho[2] / rho[1]);
  const Eigen::Matrix<double, 1, 6> rtJ = r.transpose() * *J;
  *J = sqrt_rho1 * (*J - (alpha / sq_norm) * r * rtJ);
}

// Scratch buffers reused across the blocks of one call.
struct Scratch {
  std::vector<double*> parameters;
  std::vector<double*> jacobians;
  Eigen::VectorXd residuals;
  RowMajorMatrix jacobian_ambient;
  TangentJacobian jacobian_tangent;
};

// Adds the block's J^T J (tangent, loss applied if asked) to H; false if the block does not
// involve the pose.
bool AccumulateBlock(const ceres::Problem& problem, const double* pose, const RowMajorMatrix& plus,
                     ceres::ResidualBlockId id, bool apply_loss, Scratch* s, Hessian6* H) {
  problem.GetParameterBlocksForResidualBlock(id, &s->parameters);
  int pose_index = -1;
  for (size_t i = 0; i < s->parameters.size(); ++i) {
    if (s->parameters[i] == pose) pose_index = static_cast<int>(i);
  }
  if (pose_index < 0) return false;
  const ceres::CostFunction* cost = problem.GetCostFunctionForResidualBlock(id);
  const int rows = cost->num_residuals();
  s->residuals.resize(rows);
  s->jacobian_ambient.resize(rows, plus.rows());
  s->jacobians.assign(s->parameters.size(), nullptr);
  s->jacobians[pose_index] = s->jacobian_ambient.data();
  if (!cost->Evaluate(s->parameters.data(), s->residuals.data(), s->jacobians.data()) ||
      !s->residuals.allFinite() || !s->jacobian_ambient.allFinite()) {
    throw LidarHessianError("a LiDAR residual block failed to evaluate or is not finite");
  }
  s->jacobian_tangent.noalias() = s->jacobian_ambient * plus;
  const ceres::LossFunction* loss = problem.GetLossFunctionForResidualBlock(id);
  if (apply_loss && loss != nullptr) ApplyLoss(*loss, s->residuals, &s->jacobian_tangent);
  H->noalias() += s->jacobian_tangent.transpose() * s->jacobian_tangent;
  return true;
}

// The chosen lists, concatenated in a fixed order (point-to-plane, angle, GICP).
std::vector<ceres::ResidualBlockId> ChosenBlocks(const LidarResidualBlocks& blocks,
                                                 const LidarHessianOptions& options) {
  std::vector<ceres::ResidualBlockId> ids;
  const auto append = [&ids](const std::vector<ceres::ResidualBlockId>& v) {
    ids.insert(ids.end(), v.begin(), v.end());
  };
  if (options.use_point_to_plane) append(blocks.point_to_plane);
  if (options.use_angle) append(blocks.angle);
  if (options.use_gicp) append(blocks.gicp);
  return ids;
}

}  // namespace

Hessian6 HessianByDirectEvaluation(const ceres::Problem& problem, const double* pose,
                                   const std::vector<ceres::ResidualBlockId>& blocks,
                                   bool apply_loss) {
  const RowMajorMatrix plus = PosePlusJacobian(problem, pose);
  Hessian6 H = Hessian6::Zero();
  Scratch scratch;
  for (ceres::ResidualBlockId id : blocks) {
    AccumulateBlock(problem, pose, plus, id, apply_loss, &scratch, &H);
  }
  return H;
}

Hessian6 HessianByProblemEvaluate(ceres::Problem& problem, double* pose,
                                  const std::vector<ceres::ResidualBlockId>& blocks,
                                  bool apply_loss) {
  PosePlusJacobian(problem, pose);  // the same checks as the direct path
  Hessian6 H = Hessian6::Zero();
  // An empty residual_blocks means "all blocks" to Ceres, so it must not reach Evaluate.
  if (blocks.empty()) return H;
  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = {pose};
  options.residual_blocks = blocks;
  options.apply_loss_function = apply_loss;
  ceres::CRSMatrix J;
  if (!problem.Evaluate(options, nullptr, nullptr, nullptr, &J)) {
    throw LidarHessianError("ceres::Problem::Evaluate failed on the LiDAR residual blocks");
  }
  if (J.num_cols != kTangent) {
    throw LidarHessianError("Problem::Evaluate gave " + std::to_string(J.num_cols) +
                            " Jacobian columns, expected 6");
  }
  Eigen::Matrix<double, 6, 1> row;
  for (int r = 0; r < J.num_rows; ++r) {
    row.setZero();
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) row(J.cols[k]) = J.values[k];
    if (!row.allFinite()) throw LidarHessianError("a LiDAR residual Jacobian is not finite");
    H.noalias() += row * row.transpose();
  }
  return H;
}

AngleResidualMean MeanAngleResidual(const ceres::Problem& problem,
                                    const std::vector<ceres::ResidualBlockId>& angle_blocks,
                                    AngleResidualLayout layout, double weight) {
  if (!(weight > 0.0 && std::isfinite(weight))) {
    throw LidarHessianError("angle_weight = " + std::to_string(weight) + " must be positive");
  }
  const int per_correspondence = layout == AngleResidualLayout::kDot ? 1 : 3;
  std::vector<double*> parameters;
  Eigen::VectorXd r;
  AngleResidualMean out;
  double sum = 0.0;
  for (ceres::ResidualBlockId id : angle_blocks) {
    const ceres::CostFunction* cost = problem.GetCostFunctionForResidualBlock(id);
    if (cost->num_residuals() % per_correspondence != 0) {
      throw LidarHessianError(
          "an angle residual block has " + std::to_string(cost->num_residuals()) +
          " residuals, not a multiple of " + std::to_string(per_correspondence));
    }
    problem.GetParameterBlocksForResidualBlock(id, &parameters);
    r.resize(cost->num_residuals());
    if (!cost->Evaluate(parameters.data(), r.data(), nullptr) || !r.allFinite()) {
      throw LidarHessianError("an angle residual block failed to evaluate or is not finite");
    }
    r /= weight;
    for (int i = 0; i < r.size(); i += per_correspondence) {
      // kCross: |u x d2| = sin(angle) and u . d2 >= 0, so 1 - u . d2 = 1 - sqrt(1 - sin^2).
      sum += layout == AngleResidualLayout::kDot
                 ? r(i)
                 : 1.0 - std::sqrt(std::max(0.0, 1.0 - r.segment<3>(i).squaredNorm()));
      ++out.count;
    }
  }
  if (out.count > 0) out.mean = sum / out.count;
  return out;
}

LidarHessian ComputeLidarHessian(ceres::Problem& problem, double* pose,
                                 const LidarResidualBlocks& blocks,
                                 const LidarHessianOptions& options) {
  const std::vector<ceres::ResidualBlockId> ids = ChosenBlocks(blocks, options);
  LidarHessian out;
  out.hessian = options.method == HessianMethod::kDirect
                    ? HessianByDirectEvaluation(problem, pose, ids, options.apply_loss)
                    : HessianByProblemEvaluate(problem, pose, ids, options.apply_loss);
  out.num_residual_blocks = static_cast<int>(ids.size());
  // The angle score needs the angle residuals even when they are left out of H.
  const AngleResidualMean angle =
      MeanAngleResidual(problem, blocks.angle, options.angle_layout, options.angle_weight);
  if (angle.count > 0) out.mean_angle_residual = angle.mean;
  out.num_angle_residuals = angle.count;
  return out;
}

}  // namespace ealio::factors
