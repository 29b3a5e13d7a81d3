// The two shapes every LiDAR residual comes in, over a single pose block (the newest state):
//   PointFactor<Term>: one point, one ceres::SizedCostFunction<Term::kResiduals, 7>;
//   BatchFactor<Term>: many points in one residual block (N * Term::kResiduals residuals),
//     which saves Ceres' per-residual-block overhead at thousands of points a scan.
// Both evaluate the same Term, so they agree to the last bit.
//
// Either may carry a TranslationMask (below): the directions it names are then invisible to
// the residuals.
//
// A Term provides `static constexpr int kResiduals` and
//   void Evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double* residual,
//                 double* jacobian) const;
// writing kResiduals residuals and, if `jacobian` is not null, a kResiduals x 7 row-major
// Jacobian with the tangent [dp, dtheta] in the first 6 columns and a zero 7th (core/pose.h).
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "core/pose.h"

namespace ealio::factors {

// R and t of a pose parameter block (the quaternion is renormalised: Ceres' numeric
// differentiation may hand over one that is slightly off the unit sphere).
inline void PoseToRt(const double* pose, Eigen::Matrix3d* R, Eigen::Vector3d* t) {
  *R = PoseRotation(pose).normalized().toRotationMatrix();
  *t = PosePosition(pose);
}

// Translation directions the LiDAR residuals must not see. A residual is evaluated at
//   t_eff = t_anchor + P (t - t_anchor),   P = I - sum_k d_k d_k^T  (orthonormal d_k),
// so its Jacobian is J_t P and it carries no information along any d_k: along a direction
// the scene does not constrain (a tunnel's axis), whatever the residuals say is the voxel
// grid's or a corner fit's, not the world's, and it must not outweigh the IMU there (Zhang et
// al. 2016 remap the solution for the same reason; masking the residuals does it inside the
// solve, with the IMU factor free to move the state along d_k). Inactive: no effect.
struct TranslationMask {
  bool active = false;
  Eigen::Matrix3d projector = Eigen::Matrix3d::Identity();
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();

  // Masks the unit directions (orthonormalised here) about `anchor`; none: inactive.
  void Set(const std::vector<Eigen::Vector3d>& directions, const Eigen::Vector3d& anchor_t);
  Eigen::Vector3d Apply(const Eigen::Vector3d& t) const {
    return anchor + projector * (t - anchor);
  }
  // J's translation columns (rows x 7 row-major, tangent [dp, dtheta]) times P.
  void MaskJacobian(int rows, double* jacobian) const;
};

inline void TranslationMask::Set(const std::vector<Eigen::Vector3d>& directions,
                                 const Eigen::Vector3d& anchor_t) {
  projector.setIdentity();
  std::vector<Eigen::Vector3d> basis;
  for (Eigen::Vector3d d : directions) {
    for (const Eigen::Vector3d& b : basis) d -= b.dot(d) * b;
    if (d.norm() < 1e-6) continue;
    basis.push_back(d.normalized());
    projector -= basis.back() * basis.back().transpose();
  }
  active = !basis.empty();
  anchor = anchor_t;
}

inline void TranslationMask::MaskJacobian(int rows, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, kPoseSize, Eigen::RowMajor>> J(jacobian, rows,
                                                                                  kPoseSize);
  J.middleCols<3>(kPos) = J.middleCols<3>(kPos) * projector;
}

template <class Term>
class PointFactor final : public ceres::SizedCostFunction<Term::kResiduals, kPoseSize> {
 public:
  explicit PointFactor(const Term& term, std::shared_ptr<const TranslationMask> mask = nullptr)
      : term_(term), mask_(std::move(mask)) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    PoseToRt(parameters[0], &R, &t);
    double* jacobian = jacobians != nullptr ? jacobians[0] : nullptr;
    const bool masked = mask_ && mask_->active;
    term_.Evaluate(R, masked ? mask_->Apply(t) : t, residuals, jacobian);
    if (masked && jacobian != nullptr) mask_->MaskJacobian(Term::kResiduals, jacobian);
    return true;
  }

  const Term& term() const { return term_; }

 private:
  Term term_;
  std::shared_ptr<const TranslationMask> mask_;
};

template <class Term>
class BatchFactor final : public ceres::CostFunction {
 public:
  // Throws std::invalid_argument on an empty batch (Ceres rejects zero residuals).
  explicit BatchFactor(std::vector<Term> terms,
                       std::shared_ptr<const TranslationMask> mask = nullptr)
      : terms_(std::move(terms)), mask_(std::move(mask)) {
    if (terms_.empty()) throw std::invalid_argument("BatchFactor: no terms");
    set_num_residuals(static_cast<int>(terms_.size()) * Term::kResiduals);
    mutable_parameter_block_sizes()->push_back(kPoseSize);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    PoseToRt(parameters[0], &R, &t);
    double* jacobian = jacobians != nullptr ? jacobians[0] : nullptr;
    const bool masked = mask_ && mask_->active;
    if (masked) t = mask_->Apply(t);
    constexpr int kRows = Term::kResiduals;
    for (size_t i = 0; i < terms_.size(); ++i) {
      terms_[i].Evaluate(R, t, residuals + i * kRows,
                         jacobian != nullptr ? jacobian + i * kRows * kPoseSize : nullptr);
    }
    if (masked && jacobian != nullptr) mask_->MaskJacobian(num_residuals(), jacobian);
    return true;
  }

  const std::vector<Term>& terms() const { return terms_; }

 private:
  std::vector<Term> terms_;
  std::shared_ptr<const TranslationMask> mask_;
};

// Splits `terms` into batches of at most `chunk` terms each (chunk >= 1). Very large blocks
// lose to cache misses inside Ceres (its per-block Jacobian scratch and validity checks no
// longer fit in cache), so a few hundred points a block is the sweet spot
// (bench/factors_benchmark.cc). The caller owns the factors.
template <class Term>
std::vector<std::unique_ptr<ceres::CostFunction>> MakeBatchFactors(
    const std::vector<Term>& terms, size_t chunk,
    const std::shared_ptr<const TranslationMask>& mask = nullptr) {
  if (chunk == 0) throw std::invalid_argument("MakeBatchFactors: chunk must be >= 1");
  std::vector<std::unique_ptr<ceres::CostFunction>> out;
  for (size_t begin = 0; begin < terms.size(); begin += chunk) {
    const size_t end = std::min(terms.size(), begin + chunk);
    out.emplace_back(
        new BatchFactor<Term>(std::vector<Term>(terms.begin() + static_cast<std::ptrdiff_t>(begin),
                                                terms.begin() + static_cast<std::ptrdiff_t>(end)),
                              mask));
  }
  return out;
}

}  // namespace ealio::factors
