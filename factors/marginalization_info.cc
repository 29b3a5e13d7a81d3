#include "factors/marginalization_info.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace ealio::factors {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Robust-loss correction of a residual block (Triggs et al., "Bundle Adjustment - A Modern
// Synthesis", Sec. 4.3): with s = |r|^2 and rho' , rho'' the loss derivatives, r and J are
// replaced by sqrt(rho')/(1 - a) r and sqrt(rho') (I - a r r^T / s) J, a the root of
// a^2/2 - a - (rho''/rho') s = 0, so that the corrected J^T J, J^T r are the loss's GN model.
void ApplyLoss(const ceres::LossFunction& loss, Eigen::VectorXd* r,
               std::vector<Eigen::MatrixXd>* jacobians) {
  const double s = r->squaredNorm();
  double rho[3];
  loss.Evaluate(s, rho);
  const double sqrt_rho1 = std::sqrt(std::max(rho[1], 0.0));
  double alpha = 0.0;
  if (s > 0.0 && rho[2] > 0.0 && rho[1] > 0.0) {
    alpha = 1.0 - std::sqrt(std::max(0.0, 1.0 + 2.0 * s * rho[2] / rho[1]));
  }
  for (Eigen::MatrixXd& J : *jacobians) {
    if (alpha != 0.0) J -= (alpha / s) * (*r) * (r->transpose() * J);
    J *= sqrt_rho1;
  }
  *r *= sqrt_rho1 / (1.0 - alpha);
}

// The pseudo-inverse of a symmetric matrix, dropping eigenvalues at or below the threshold.
Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& A, const MarginalizationParams& params) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (A + A.transpose()));
  const double max_eig = std::max(eig.eigenvalues().maxCoeff(), 0.0);
  const double tol =
      std::max(params.eigenvalue_threshold, params.relative_eigenvalue_threshold * max_eig);
  const Eigen::VectorXd inv =
      (eig.eigenvalues().array() > tol).select(eig.eigenvalues().cwiseInverse(), 0.0);
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

void MarginalizationInfo::SetManifold(double* block, const ceres::Manifold* manifold) {
  if (index_.count(block) != 0) {
    throw std::invalid_argument("MarginalizationInfo::SetManifold: block already in use");
  }
  manifolds_[block] = manifold;
}

int MarginalizationInfo::FindOrAddBlock(double* address, int ambient_size) {
  const auto it = index_.find(address);
  if (it != index_.end()) {
    if (blocks_[it->second].ambient_size != ambient_size) {
      throw std::invalid_argument("MarginalizationInfo: a block is used with two sizes");
    }
    return it->second;
  }
  const auto m = manifolds_.find(address);
  const ceres::Manifold* manifold = m == manifolds_.end() ? nullptr : m->second;
  if (manifold != nullptr && manifold->AmbientSize() != ambient_size) {
    throw std::invalid_argument("MarginalizationInfo: manifold size does not match the block");
  }
  const int tangent = manifold == nullptr ? ambient_size : manifold->TangentSize();
  blocks_.push_back({address, ambient_size, tangent, manifold, false,
                     std::vector<double>(address, address + ambient_size)});
  index_[address] = static_cast<int>(blocks_.size()) - 1;
  return index_[address];
}

void MarginalizationInfo::AddResidualBlock(const ceres::CostFunction* cost,
                                           const ceres::LossFunction* loss,
                                           const std::vector<double*>& parameter_blocks,
                                           const std::vector<int>& drop) {
  if (cost == nullptr || cost->parameter_block_sizes().size() != parameter_blocks.size()) {
    throw std::invalid_argument("MarginalizationInfo: cost function and blocks do not match");
  }
  Linearized lin;
  for (size_t i = 0; i < parameter_blocks.size(); ++i) {
    lin.blocks.push_back(FindOrAddBlock(parameter_blocks[i], cost->parameter_block_sizes()[i]));
  }
  for (int d : drop) {
    if (d < 0 || d >= static_cast<int>(parameter_blocks.size())) {
      throw std::invalid_argument("MarginalizationInfo: drop index out of range");
    }
    blocks_[lin.blocks[d]].drop = true;
  }
  // Evaluate at the stored linearisation values, so that every block is linearised at one x0.
  const int rows = cost->num_residuals();
  std::vector<const double*> values;
  std::vector<RowMatrix> ambient;
  std::vector<double*> jac_ptrs;
  for (int b : lin.blocks) {
    values.push_back(blocks_[b].x0.data());
    ambient.emplace_back(rows, blocks_[b].ambient_size);
  }
  for (RowMatrix& J : ambient) jac_ptrs.push_back(J.data());
  lin.residual.resize(rows);
  if (!cost->Evaluate(values.data(), lin.residual.data(), jac_ptrs.data()) ||
      !lin.residual.allFinite()) {
    throw std::invalid_argument("MarginalizationInfo: residual block failed to evaluate");
  }
  for (size_t i = 0; i < lin.blocks.size(); ++i) {
    const Block& b = blocks_[lin.blocks[i]];
    if (b.manifold == nullptr) {
      lin.jacobians.emplace_back(ambient[i]);
      continue;
    }
    RowMatrix P(b.ambient_size, b.tangent_size);
    b.manifold->PlusJacobian(b.x0.data(), P.data());
    lin.jacobians.emplace_back(ambient[i] * P);  // tangent Jacobian, as Ceres forms it
  }
  if (loss != nullptr) ApplyLoss(*loss, &lin.residual, &lin.jacobians);
  residuals_.push_back(std::move(lin));
}

std::unique_ptr<MarginalizationFactor> MarginalizationInfo::Marginalize() const {
  if (residuals_.empty()) throw std::runtime_error("MarginalizationInfo: no residual blocks");
  // Tangent offsets: dropped blocks first, then kept, each group in order of appearance.
  std::vector<int> offset(blocks_.size());
  int m = 0, n = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < blocks_.size(); ++i) {
      if (blocks_[i].drop != (pass == 0)) continue;
      offset[i] = n;
      n += blocks_[i].tangent_size;
    }
    if (pass == 0) m = n;
  }
  const int k = n - m;
  if (k == 0) throw std::runtime_error("MarginalizationInfo: every block is dropped");

  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  for (const Linearized& lin : residuals_) {
    for (size_t a = 0; a < lin.blocks.size(); ++a) {
      const int oa = offset[lin.blocks[a]];
      const Eigen::MatrixXd& Ja = lin.jacobians[a];
      g.segment(oa, Ja.cols()) += Ja.transpose() * lin.residual;
      for (size_t b = 0; b < lin.blocks.size(); ++b) {
        const Eigen::MatrixXd& Jb = lin.jacobians[b];
        H.block(oa, offset[lin.blocks[b]], Ja.cols(), Jb.cols()) += Ja.transpose() * Jb;
      }
    }
  }

  Eigen::MatrixXd H_star = H.bottomRightCorner(k, k);
  Eigen::VectorXd g_star = g.tail(k);
  if (m > 0) {
    const Eigen::MatrixXd H_mm_inv = PseudoInverse(H.topLeftCorner(m, m), params_);
    const Eigen::MatrixXd H_km = H.bottomLeftCorner(k, m);
    H_star -= H_km * H_mm_inv * H_km.transpose();
    g_star -= H_km * H_mm_inv * g.head(m);
  }

  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (H_star + H_star.transpose()));
  const Eigen::VectorXd& l = eig.eigenvalues();
  const double tol = std::max(params_.eigenvalue_threshold,
                              params_.relative_eigenvalue_threshold * std::max(l.maxCoeff(), 0.0));
  const Eigen::VectorXd sqrt_l = (l.array() > tol).select(l.cwiseSqrt(), 0.0);
  const Eigen::VectorXd inv_sqrt_l = (l.array() > tol).select(l.cwiseSqrt().cwiseInverse(), 0.0);
  const Eigen::MatrixXd Vt = eig.eigenvectors().transpose();
  Eigen::MatrixXd J0 = sqrt_l.asDiagonal() * Vt;
  Eigen::VectorXd r0 = inv_sqrt_l.asDiagonal() * (Vt * g_star);

  std::vector<KeptBlock> kept;
  for (const Block& b : blocks_) {
    if (!b.drop) kept.push_back({b.address, b.ambient_size, b.tangent_size, b.manifold, b.x0});
  }
  return std::make_unique<MarginalizationFactor>(std::move(kept), std::move(J0), std::move(r0));
}

}  // namespace ealio::factors
