#include "factors/zero_velocity_factor.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Core>

namespace ealio::factors {

ZeroVelocityFactor::ZeroVelocityFactor(double sigma) {
  if (!std::isfinite(sigma) || !(sigma > 0.0)) {
    throw std::invalid_argument("ZeroVelocityFactor: sigma must be finite and positive");
  }
  inv_sigma_ = 1.0 / sigma;
}

bool ZeroVelocityFactor::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> v(parameters[0]);
  Eigen::Map<Eigen::Vector3d> e(residuals);
  e = inv_sigma_ * v;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    // de/dv = I / sigma; the biases do not enter.
    Eigen::Map<Eigen::Matrix<double, 3, kSpeedBiasSize, Eigen::RowMajor>> J(jacobians[0]);
    J.setZero();
    J.leftCols<3>().diagonal().setConstant(inv_sigma_);
  }
  return true;
}

}  // namespace ealio::factors
