// Marginalisation of the states leaving the sliding window, by a Schur complement.
//
// Collect every residual block touching a state to be dropped (IMU factors, LiDAR factors of
// that scan, the previous prior), each with the indices of its parameter blocks to drop.
// Marginalize() linearises them all at the current values x0, builds the Gauss-Newton system
// in the tangent spaces, H = sum J^T J and g = sum J^T r (robust losses applied as Ceres does,
// with the Triggs correction), orders it [dropped m | kept k] and takes the Schur complement
//   H* = H_kk - H_km H_mm^+ H_mk,   g* = g_k - H_km H_mm^+ g_m,
// with H_mm^+ the pseudo-inverse keeping eigenvalues above the threshold. H* = V diag(l) V^T
// is then factored as J0 = diag(sqrt(l)) V^T, r0 = diag(1/sqrt(l)) V^T g* (eigenvalues under
// the threshold give zero rows), so that J0^T J0 = H* and J0^T r0 = g*: the prior
// 1/2 |r0 + J0 dx|^2 has the marginal's gradient and Hessian at x0.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <Eigen/Core>

#include "factors/marginalization_factor.h"

namespace ealio::factors {

struct MarginalizationParams {
  // Eigenvalues of H_mm and H* at or below max(eigenvalue_threshold,
  // relative_eigenvalue_threshold * largest eigenvalue) are treated as zero.
  double eigenvalue_threshold = 1e-8;
  double relative_eigenvalue_threshold = 1e-14;
};

class MarginalizationInfo {
 public:
  explicit MarginalizationInfo(const MarginalizationParams& params = {}) : params_(params) {}

  // The manifold of a parameter block (not owned; unregistered blocks are Euclidean). Must be
  // called before the block's first AddResidualBlock. Throws std::invalid_argument if the block
  // is already known.
  void SetManifold(double* block, const ceres::Manifold* manifold);

  // Linearises one residual block at the current values of its parameter blocks (a block's
  // value is read once, when it is first seen). `cost` and `loss` (may be null) are used only
  // during this call. `drop` lists indices into `parameter_blocks` of the blocks to
  // marginalise. Throws std::invalid_argument on bad indices, sizes or a failed evaluation.
  void AddResidualBlock(const ceres::CostFunction* cost, const ceres::LossFunction* loss,
                        const std::vector<double*>& parameter_blocks, const std::vector<int>& drop);

  // The prior over the kept blocks (in order of first appearance). Throws std::runtime_error
  // if no residual was added or no block is kept.
  std::unique_ptr<MarginalizationFactor> Marginalize() const;

 private:
  struct Block {
    double* address;
    int ambient_size;
    int tangent_size;
    const ceres::Manifold* manifold;
    bool drop;
    std::vector<double> x0;
  };
  struct Linearized {
    std::vector<int> blocks;
    std::vector<Eigen::MatrixXd> jacobians;  // tangent, one per block
    Eigen::VectorXd residual;
  };
  int FindOrAddBlock(double* address, int ambient_size);

  MarginalizationParams params_;
  std::vector<Block> blocks_;
  std::map<const double*, int> index_;  // lookup only; the order is blocks_'
  std::map<const double*, const ceres::Manifold*> manifolds_;
  std::vector<Linearized> residuals_;
};

}  // namespace ealio::factors
