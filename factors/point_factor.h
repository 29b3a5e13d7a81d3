// The two shapes every LiDAR residual comes in, over a single pose block (the newest state):
//   PointFactor<Term>: one point, one ceres::SizedCostFunction<Term::kResiduals, 7>;
//   BatchFactor<Term>: many points in one residual block (N * Term::kResiduals residuals),
//     which saves Ceres' per-residual-block overhead at thousands of points a scan.
// Both evaluate the same Term, so they agree to the last bit.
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

template <class Term>
class PointFactor final : public ceres::SizedCostFunction<Term::kResiduals, kPoseSize> {
 public:
  explicit PointFactor(const Term& term) : term_(term) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    PoseToRt(parameters[0], &R, &t);
    term_.Evaluate(R, t, residuals, jacobians != nullptr ? jacobians[0] : nullptr);
    return true;
  }

  const Term& term() const { return term_; }

 private:
  Term term_;
};

template <class Term>
class BatchFactor final : public ceres::CostFunction {
 public:
  // Throws std::invalid_argument on an empty batch (Ceres rejects zero residuals).
  explicit BatchFactor(std::vector<Term> terms) : terms_(std::move(terms)) {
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
    constexpr int kRows = Term::kResiduals;
    for (size_t i = 0; i < terms_.size(); ++i) {
      terms_[i].Evaluate(R, t, residuals + i * kRows,
                         jacobian != nullptr ? jacobian + i * kRows * kPoseSize : nullptr);
    }
    return true;
  }

  const std::vector<Term>& terms() const { return terms_; }

 private:
  std::vector<Term> terms_;
};

// Splits `terms` into batches of at most `chunk` terms each (chunk >= 1). Very large blocks
// lose to cache misses inside Ceres (its per-block Jacobian scratch and validity checks no
// longer fit in cache), so a few hundred points a block is the sweet spot
// (bench/factors_benchmark.cc). The caller owns the factors.
template <class Term>
std::vector<std::unique_ptr<ceres::CostFunction>> MakeBatchFactors(const std::vector<Term>& terms,
                                                                   size_t chunk) {
  if (chunk == 0) throw std::invalid_argument("MakeBatchFactors: chunk must be >= 1");
  std::vector<std::unique_ptr<ceres::CostFunction>> out;
  for (size_t begin = 0; begin < terms.size(); begin += chunk) {
    const size_t end = std::min(terms.size(), begin + chunk);
    out.emplace_back(
        new BatchFactor<Term>(std::vector<Term>(terms.begin() + static_cast<std::ptrdiff_t>(begin),
                                                terms.begin() + static_cast<std::ptrdiff_t>(end))));
  }
  return out;
}

}  // namespace ealio::factors
