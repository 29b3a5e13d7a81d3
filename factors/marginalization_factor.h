// The linearised prior left behind when states leave the sliding window:
//   r(x) = r0 + J0 * (x [-] x0),
// with x [-] x0 the per-block tangent difference (the manifold's Minus, Euclidean otherwise).
// J0 and r0 come from MarginalizationInfo (factors/marginalization_info.h): J0^T J0 is the
// Schur complement H* of the marginalised states and J0^T r0 the matching gradient, so the
// prior's Gauss-Newton model equals the marginal at x0. J0 is kept fixed (first-estimate
// Jacobian) while the residual moves linearly with the kept states.
#pragma once

#include <vector>

#include <ceres/cost_function.h>
#include <ceres/manifold.h>
#include <Eigen/Core>

namespace ealio::factors {

struct KeptBlock {
  double* address = nullptr;  // the block's address when it was marginalised (bookkeeping)
  int ambient_size = 0;
  int tangent_size = 0;
  const ceres::Manifold* manifold = nullptr;  // not owned; nullptr = Euclidean
  std::vector<double> x0;                     // the linearisation value
};

class MarginalizationFactor final : public ceres::CostFunction {
 public:
  // J0: (rows x sum of tangent sizes), r0: rows. Throws std::invalid_argument on mismatched
  // sizes or no blocks.
  MarginalizationFactor(std::vector<KeptBlock> blocks, Eigen::MatrixXd J0, Eigen::VectorXd r0);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // The kept blocks, in the order the factor's parameter blocks must be given to Ceres.
  const std::vector<KeptBlock>& blocks() const { return blocks_; }
  std::vector<double*> parameter_blocks() const;
  const Eigen::MatrixXd& jacobian() const { return J0_; }
  const Eigen::VectorXd& residual() const { return r0_; }
  // The prior's information in the tangent space at x0, J0^T J0.
  Eigen::MatrixXd Hessian() const { return J0_.transpose() * J0_; }

 private:
  // d (x [-] x0) / d eps for x <- x [+] eps, at eps = 0 (tangent x tangent).
  Eigen::MatrixXd TangentMinusJacobian(const KeptBlock& block, const double* x) const;
  // Ambient Jacobian A with A * PlusJacobian(x) = J_tangent (for the pose manifold [J_t, 0]).
  Eigen::MatrixXd ToAmbient(const KeptBlock& block, const double* x,
                            const Eigen::MatrixXd& J_tangent) const;

  std::vector<KeptBlock> blocks_;
  std::vector<int> offsets_;  // tangent column offset of each block in J0
  Eigen::MatrixXd J0_;
  Eigen::VectorXd r0_;
};

}  // namespace ealio::factors
