// The approximate Hessian H = sum J^T J of the paper's eq. (8), taken from a solved Ceres
// problem: the LiDAR residual blocks of the newest scan, differentiated w.r.t. the newest pose
// only, in the 6-dim tangent [dp, dtheta] of core/pose.h. degeneracy/ turns it into scores.
//
// Which residuals: the paper accumulates "point-to-plane distance residuals and normal-vector
// angle residuals"; that is the default. GICP residuals can be added. The caller passes the
// residual-block ids per type, as it recorded them when it built the window.
//
// Two ways to get the Jacobians, giving the same H (tested):
//   kDirect           calls each block's CostFunction::Evaluate with only the pose Jacobian
//                     requested, right-multiplies it by the pose manifold's PlusJacobian
//                     ([I6; 0] for ealio's pose manifold, so this just keeps the tangent
//                     columns) and accumulates J^T J in a fixed-size 6x6.
//   kProblemEvaluate  ceres::Problem::Evaluate with residual_blocks = the chosen blocks and
//                     parameter_blocks = {pose}, then sums J^T J over the rows of the CRS
//                     Jacobian (Ceres applies the manifold itself).
// kDirect is the default: for 5,000 point-to-plane residuals bench/degeneracy_benchmark.cc
// measures it 2.7x faster than Problem::Evaluate with per-point blocks (0.31 vs 0.84 ms CPU)
// and 1.6x faster with one batched block (0.13 vs 0.21 ms), because Problem::Evaluate builds a
// reduced program and a sparse Jacobian on every call.
//
// Loss functions: by default (apply_loss = true) each block's J is reweighted exactly as Ceres
// does inside the solver (the Triggs correction, clamped to sqrt(rho') scaling where rho'' <= 0,
// which is the whole outlier region of the robust losses). So H is the Gauss-Newton Hessian the
// solver actually used: a down-weighted outlier correspondence must not make a scan look well
// constrained. apply_loss = false gives the plain sum J^T J of eq. (8).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/problem.h>
#include <Eigen/Core>

namespace ealio::factors {

class LidarHessianError : public std::invalid_argument {
 public:
  explicit LidarHessianError(const std::string& what) : std::invalid_argument(what) {}
};

// The LiDAR residual blocks of the newest scan, per type. Blocks that do not involve the pose
// contribute nothing. Every id must belong to the problem (Ceres CHECKs that).
struct LidarResidualBlocks {
  std::vector<ceres::ResidualBlockId> point_to_plane;
  std::vector<ceres::ResidualBlockId> angle;  // see AngleResidualLayout
  std::vector<ceres::ResidualBlockId> gicp;
};

enum class HessianMethod { kDirect, kProblemEvaluate };

// How e_theta is read from the angle blocks (factors/angle_factor.h), per- point or batched:
//   kDot    one residual per correspondence, w (1 - u . d2) = w e_theta (the paper's eq. 3);
//   kCross  three per correspondence, w (u x d2); e_theta = 1 - sqrt(1 - |u x d2|^2), which is
//           1 - u . d2 because the factor fixes the sign of d2 so that u . d2 >= 0.
enum class AngleResidualLayout { kDot, kCross };

struct LidarHessianOptions {
  bool use_point_to_plane = true;  // paper, Sec. III-C
  bool use_angle = true;           // paper, Sec. III-C
  bool use_gicp = false;           // not in the paper's H; optional
  bool apply_loss = true;          // see the header comment
  AngleResidualLayout angle_layout = AngleResidualLayout::kDot;
  double angle_weight = 1.0;  // the w the angle factors were built with; divided out of e_theta
  HessianMethod method = HessianMethod::kDirect;
};

struct LidarHessian {
  Eigen::Matrix<double, 6, 6> hessian = Eigen::Matrix<double, 6, 6>::Zero();  // [dp, dtheta]
  // Eq. (13): the mean of the raw (loss-free) angle residuals over the angle blocks; empty if
  // there were none (then degeneracy/ fuses no angle score).
  std::optional<double> mean_angle_residual;
  int num_residual_blocks = 0;  // blocks accumulated into H
  int num_angle_residuals = 0;  // N of eq. (13): angle correspondences
};

// H and e_theta_bar for the chosen blocks at the values currently stored in the parameter
// blocks. Throws LidarHessianError if the pose is not in the problem, its tangent size is not 6,
// a block fails to evaluate or gives a non-finite value, an angle block's size does not fit
// the layout, or angle_weight is not positive.
LidarHessian ComputeLidarHessian(ceres::Problem& problem, double* pose,
                                 const LidarResidualBlocks& blocks,
                                 const LidarHessianOptions& options = {});

// The two accumulation paths on one list of blocks (exposed for tests and benchmarks).
Eigen::Matrix<double, 6, 6> HessianByDirectEvaluation(
    const ceres::Problem& problem, const double* pose,
    const std::vector<ceres::ResidualBlockId>& blocks, bool apply_loss);
Eigen::Matrix<double, 6, 6> HessianByProblemEvaluate(
    ceres::Problem& problem, double* pose, const std::vector<ceres::ResidualBlockId>& blocks,
    bool apply_loss);

// Eq. (13): the mean e_theta over the correspondences of the angle blocks and their number N.
struct AngleResidualMean {
  double mean = 0.0;
  int count = 0;
};
AngleResidualMean MeanAngleResidual(const ceres::Problem& problem,
                                    const std::vector<ceres::ResidualBlockId>& angle_blocks,
                                    AngleResidualLayout layout = AngleResidualLayout::kDot,
                                    double weight = 1.0);

}  // namespace ealio::factors
