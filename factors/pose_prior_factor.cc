#include "factors/pose_prior_factor.h"

#include <cmath>
#include <stdexcept>

#include "core/so3.h"

namespace ealio::factors {

PosePriorFactor::PosePriorFactor(const Eigen::Vector3d& p0, const Eigen::Quaterniond& q0,
                                 double sigma_p, double sigma_r)
    : p0_(p0), q0_inverse_(q0.normalized().conjugate()) {
  for (double sigma : {sigma_p, sigma_r}) {
    if (!std::isfinite(sigma) || !(sigma > 0.0)) {
      throw std::invalid_argument("PosePriorFactor: sigmas must be finite and positive");
    }
  }
  inv_sigma_p_ = 1.0 / sigma_p;
  inv_sigma_r_ = 1.0 / sigma_r;
}

bool PosePriorFactor::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const double* pose = parameters[0];
  const Eigen::Vector3d phi = so3::LogQuat(q0_inverse_ * PoseRotation(pose).normalized());
  Eigen::Map<Eigen::Matrix<double, 6, 1>> e(residuals);
  e.segment<3>(kPos) = inv_sigma_p_ * (PosePosition(pose) - p0_);
  e.segment<3>(kRot) = inv_sigma_r_ * phi;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    // Right perturbation R Exp(d): Log(R0^T R Exp(d)) = phi + Jr^-1(phi) d to first order.
    Eigen::Map<Eigen::Matrix<double, 6, kPoseSize, Eigen::RowMajor>> J(jacobians[0]);
    J.setZero();
    J.block<3, 3>(kPos, kPos).diagonal().setConstant(inv_sigma_p_);
    J.block<3, 3>(kRot, kRot) = inv_sigma_r_ * so3::RightJacobianInverse(phi);
  }
  return true;
}

}  // namespace ealio::factors
