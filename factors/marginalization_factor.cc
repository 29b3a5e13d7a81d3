#include "factors/marginalization_factor.h"

#include <stdexcept>
#include <utility>

#include <Eigen/Cholesky>

#include "factors/pose_manifold.h"

namespace ealio::factors {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// x [-] x0 for one block.
Eigen::VectorXd BlockMinus(const KeptBlock& block, const double* x, const double* x0) {
  Eigen::VectorXd d(block.tangent_size);
  if (block.manifold == nullptr) {
    for (int i = 0; i < block.ambient_size; ++i) d[i] = x[i] - x0[i];
  } else if (!block.manifold->Minus(x, x0, d.data())) {
    throw std::runtime_error("MarginalizationFactor: manifold Minus failed");
  }
  return d;
}

}  // namespace

MarginalizationFactor::MarginalizationFactor(std::vector<KeptBlock> blocks, Eigen::MatrixXd J0,
                                             Eigen::VectorXd r0)
    : blocks_(std::move(blocks)), J0_(std::move(J0)), r0_(std::move(r0)) {
  if (blocks_.empty()) throw std::invalid_argument("MarginalizationFactor: no kept blocks");
  int cols = 0;
  for (const KeptBlock& b : blocks_) {
    if (static_cast<int>(b.x0.size()) != b.ambient_size || b.tangent_size <= 0 ||
        (b.manifold == nullptr && b.tangent_size != b.ambient_size)) {
      throw std::invalid_argument("MarginalizationFactor: inconsistent block sizes");
    }
    offsets_.push_back(cols);
    cols += b.tangent_size;
    mutable_parameter_block_sizes()->push_back(b.ambient_size);
  }
  if (J0_.cols() != cols || J0_.rows() != r0_.size() || r0_.size() == 0) {
    throw std::invalid_argument("MarginalizationFactor: J0 / r0 do not match the blocks");
  }
  set_num_residuals(static_cast<int>(r0_.size()));
}

std::vector<double*> MarginalizationFactor::parameter_blocks() const {
  std::vector<double*> out;
  for (const KeptBlock& b : blocks_) out.push_back(b.address);
  return out;
}

bool MarginalizationFactor::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  Eigen::Map<Eigen::VectorXd> r(residuals, num_residuals());
  r = r0_;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const KeptBlock& b = blocks_[k];
    r += J0_.middleCols(offsets_[k], b.tangent_size) * BlockMinus(b, parameters[k], b.x0.data());
  }
  if (jacobians == nullptr) return true;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    if (jacobians[k] == nullptr) continue;
    const KeptBlock& b = blocks_[k];
    const Eigen::MatrixXd J_t =
        J0_.middleCols(offsets_[k], b.tangent_size) * TangentMinusJacobian(b, parameters[k]);
    Eigen::Map<RowMatrix>(jacobians[k], num_residuals(), b.ambient_size) =
        ToAmbient(b, parameters[k], J_t);
  }
  return true;
}

Eigen::MatrixXd MarginalizationFactor::TangentMinusJacobian(const KeptBlock& block,
                                                            const double* x) const {
  if (block.manifold == nullptr)
    return Eigen::MatrixXd::Identity(block.tangent_size, block.tangent_size);
  if (dynamic_cast<const PoseManifold*>(block.manifold) != nullptr) {
    return PoseManifold::MinusTangentJacobian(x, block.x0.data());
  }
  // Any other manifold: central differences of Minus(Plus(x, eps), x0).
  constexpr double kStep = 1e-6;
  Eigen::MatrixXd J(block.tangent_size, block.tangent_size);
  std::vector<double> xp(block.ambient_size), xm(block.ambient_size);
  for (int i = 0; i < block.tangent_size; ++i) {
    Eigen::VectorXd eps = Eigen::VectorXd::Zero(block.tangent_size);
    eps[i] = kStep;
    block.manifold->Plus(x, eps.data(), xp.data());
    eps[i] = -kStep;
    block.manifold->Plus(x, eps.data(), xm.data());
    J.col(i) = (BlockMinus(block, xp.data(), block.x0.data()) -
                BlockMinus(block, xm.data(), block.x0.data())) /
               (2.0 * kStep);
  }
  return J;
}

Eigen::MatrixXd MarginalizationFactor::ToAmbient(const KeptBlock& block, const double* x,
                                                 const Eigen::MatrixXd& J_tangent) const {
  if (block.manifold == nullptr) return J_tangent;
  RowMatrix P(block.ambient_size, block.tangent_size);
  block.manifold->PlusJacobian(x, P.data());
  // A = J_t (P^T P)^-1 P^T satisfies A P = J_t; for the pose manifold P = [I6; 0], A = [J_t, 0].
  const Eigen::MatrixXd PtP = P.transpose() * P;
  return J_tangent * PtP.ldlt().solve(P.transpose());
}

}  // namespace ealio::factors
