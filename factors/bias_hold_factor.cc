#include "factors/bias_hold_factor.h"

#include <cmath>
#include <stdexcept>

namespace ealio::factors {
namespace {

constexpr int kAccBiasOffset = 3;  // [v, b_a, b_g]

}  // namespace

BiasHoldFactor::BiasHoldFactor(const std::vector<Eigen::Vector3d>& directions_body,
                               const Eigen::Vector3d& held, double sigma)
    : held_(held) {
  if (directions_body.empty() || directions_body.size() > 3) {
    throw std::invalid_argument("BiasHoldFactor: 1 to 3 directions");
  }
  if (!held.allFinite() || !std::isfinite(sigma) || !(sigma > 0.0)) {
    throw std::invalid_argument("BiasHoldFactor: held must be finite, sigma finite and positive");
  }
  for (const Eigen::Vector3d& d : directions_body) {
    if (!d.allFinite() || !(d.norm() > 0.0)) {
      throw std::invalid_argument("BiasHoldFactor: directions must be finite and non-zero");
    }
    directions_.push_back(d.normalized());
  }
  inv_sigma_ = 1.0 / sigma;
  set_num_residuals(static_cast<int>(directions_.size()));
  mutable_parameter_block_sizes()->push_back(kSpeedBiasSize);
}

bool BiasHoldFactor::Evaluate(double const* const* parameters, double* residuals,
                              double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> b_a(parameters[0] + kAccBiasOffset);
  const int n = static_cast<int>(directions_.size());
  for (int i = 0; i < n; ++i) residuals[i] = inv_sigma_ * directions_[i].dot(b_a - held_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    // de_i/db_a = d_i^T / sigma; the velocity and the gyroscope bias do not enter.
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, kSpeedBiasSize, Eigen::RowMajor>> J(
        jacobians[0], n, kSpeedBiasSize);
    J.setZero();
    for (int i = 0; i < n; ++i) {
      J.block<1, 3>(i, kAccBiasOffset) = inv_sigma_ * directions_[i].transpose();
    }
  }
  return true;
}

}  // namespace ealio::factors
