#include "factors/pose_manifold.h"

#include "core/pose.h"
#include "core/so3.h"

namespace ealio::factors {

using RowMajor76 = Eigen::Matrix<double, 7, 6, Eigen::RowMajor>;
using RowMajor67 = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Vector3d> dp(delta);
  const Eigen::Map<const Eigen::Vector3d> dtheta(delta + 3);
  const Eigen::Quaterniond q = PoseRotation(x) * so3::ExpQuat(dtheta);
  SetPose(PosePosition(x) + dp, q, x_plus_delta);
  return true;
}

bool PoseManifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<RowMajor76> J(jacobian);
  J.setZero();
  J.topRows<6>().setIdentity();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Eigen::Vector3d> dp(y_minus_x);
  Eigen::Map<Eigen::Vector3d> dtheta(y_minus_x + 3);
  dp = PosePosition(y) - PosePosition(x);
  dtheta = so3::LogQuat(PoseRotation(x).conjugate() * PoseRotation(y));
  return true;
}

bool PoseManifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  Eigen::Map<RowMajor67> J(jacobian);
  J.setZero();
  J.leftCols<6>().setIdentity();
  return true;
}

Eigen::Matrix<double, 6, 6> PoseManifold::MinusTangentJacobian(const double* y, const double* x) {
  // Log(R_x^T R_y Exp(eps)) ~= Log(R_x^T R_y) + Jr^-1(Log(R_x^T R_y)) eps.
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
  const Eigen::Vector3d phi = so3::LogQuat(PoseRotation(x).conjugate() * PoseRotation(y));
  J.block<3, 3>(3, 3) = so3::RightJacobianInverse(phi);
  return J;
}

}  // namespace ealio::factors
