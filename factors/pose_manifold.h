// The manifold of a pose parameter block [p(3), q(4: x y z w)] (core/pose.h).
//
// Plus:  p <- p + dp,  R <- R * Exp(dtheta)         (right perturbation, tangent [dp, dtheta])
// Minus: Minus(y, x) = [p_y - p_x, Log(R_x^T R_y)]  (the inverse of Plus)
//
// PlusJacobian is the constant [I6; 0] and MinusJacobian the constant [I6, 0], by convention,
// not the derivatives of the quaternion maps: ealio's cost functions already write their pose
// Jacobians in tangent coordinates (first 6 columns, 7th zero), so Ceres' chain rule
// J_ambient * PlusJacobian leaves them untouched and sum(J^T J) read off Ceres is the 6x6
// tangent Hessian. Consequently Ceres' HasCorrectPlusJacobianAt / HasCorrectMinusJacobianAt
// invariants do not hold for this manifold, on purpose; every other invariant does.
//
// The speed-bias block [v, b_a, b_g] is plain Euclidean: it needs no manifold.
#pragma once

#include <ceres/manifold.h>
#include <Eigen/Core>

namespace ealio::factors {

class PoseManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

  // d Minus(Plus(y, eps), x) / d eps at eps = 0, a 6x6 matrix: [I 0; 0 Jr^-1(Log(R_x^T R_y))].
  // The marginalization prior needs it to express its Jacobian in the tangent space at y.
  static Eigen::Matrix<double, 6, 6> MinusTangentJacobian(const double* y, const double* x);
};

}  // namespace ealio::factors
