#include "factors/imu_factor.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/so3.h"

namespace ealio::factors {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using RowJac7 = Eigen::Matrix<double, 15, kPoseSize, Eigen::RowMajor>;
using RowJac9 = Eigen::Matrix<double, 15, kSpeedBiasSize, Eigen::RowMajor>;

Matrix15d SqrtInformation(const Matrix15d& covariance, const ImuFactorParams& params) {
  if (!covariance.allFinite()) throw std::invalid_argument("ImuFactor: non-finite covariance");
  const Eigen::SelfAdjointEigenSolver<Matrix15d> eig(0.5 * (covariance + covariance.transpose()));
  const double max_eig = eig.eigenvalues().maxCoeff();
  if (!(max_eig > 0.0)) throw std::invalid_argument("ImuFactor: zero preintegration covariance");
  const double floor = std::max(params.min_eigenvalue, params.relative_min_eigenvalue * max_eig);
  const Vector15d inv = eig.eigenvalues().cwiseMax(floor).cwiseInverse();
  const Matrix15d information =
      eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  // Information = U^T U (U upper-triangular from the LLT), so L = U.
  const Eigen::LLT<Matrix15d> llt(0.5 * (information + information.transpose()));
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("ImuFactor: information is not positive definite");
  }
  return llt.matrixU();
}

}  // namespace

ImuFactor::ImuFactor(const Preintegration& preintegration, const ImuFactorParams& params,
                     Gravity gravity)
    : preintegration_(preintegration) {
  set_num_residuals(15);
  std::vector<int32_t>* sizes = mutable_parameter_block_sizes();
  *sizes = {kPoseSize, kSpeedBiasSize, kPoseSize, kSpeedBiasSize};
  if (gravity == Gravity::kEstimated) sizes->push_back(kGravityTiltSize);
  if (!(preintegration.delta_t() > 0.0)) {
    throw std::invalid_argument("ImuFactor: preintegration interval must be positive");
  }
  sqrt_info_ = SqrtInformation(preintegration.covariance(), params);
}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const Preintegration& pre = preintegration_;
  const Eigen::Quaterniond qi = PoseRotation(parameters[0]).normalized();
  const Eigen::Quaterniond qj = PoseRotation(parameters[2]).normalized();
  const Vector3d pi = PosePosition(parameters[0]), pj = PosePosition(parameters[2]);
  const Eigen::Map<const Vector3d> vi(parameters[1]), bai(parameters[1] + 3),
      bgi(parameters[1] + 6);
  const Eigen::Map<const Vector3d> vj(parameters[3]), baj(parameters[3] + 3),
      bgj(parameters[3] + 6);
  const double dt = pre.delta_t();
  const bool tilted = estimates_gravity();
  const Eigen::Vector2d theta =
      tilted ? Eigen::Vector2d(parameters[4][0], parameters[4][1]) : Eigen::Vector2d::Zero();
  const Vector3d g =
      tilted ? TiltedGravity(theta, pre.noise().gravity) : GravityVector(pre.noise().gravity);
  const Matrix3d Ri_t = qi.toRotationMatrix().transpose();

  const Vector3d dp_world = pj - pi - vi * dt - 0.5 * g * dt * dt;
  const Vector3d dv_world = vj - vi - g * dt;
  const Vector3d dbg = bgi - pre.bias_gyro();
  const Eigen::Quaterniond dq_corr = pre.CorrectedDeltaQ(bgi);
  Vector15d r;
  r.segment<3>(kPreP) = Ri_t * dp_world - pre.CorrectedDeltaP(bai, bgi);
  r.segment<3>(kPreR) = so3::LogQuat(dq_corr.conjugate() * qi.conjugate() * qj);
  r.segment<3>(kPreV) = Ri_t * dv_world - pre.CorrectedDeltaV(bai, bgi);
  r.segment<3>(kPreBa) = baj - bai;
  r.segment<3>(kPreBg) = bgj - bgi;
  Eigen::Map<Vector15d> e(residuals);
  e = sqrt_info_ * r;
  if (jacobians == nullptr) return true;

  /* Derivation (right perturbations R <- R Exp(d), p <- p + dp; E = Exp(r_theta)):
     - (R_i Exp(d))^T a ~= R_i^T a + [R_i^T a]x d, so dr_p/dtheta_i = [R_i^T dp_world]x and
       dr_v/dtheta_i = [R_i^T dv_world]x; dr_p/dp_i = -R_i^T, dr_p/dp_j = R_i^T.
     - dR~^T Exp(-d) R_i^T R_j = E Exp(-R_j^T R_i d), so dr_theta/dtheta_i = -Jr^-1(r) R_j^T R_i;
       dR~^T R_i^T R_j Exp(d) = E Exp(d), so dr_theta/dtheta_j = Jr^-1(r).
     - dR~ = dR Exp(J_Rg db_g): a change d of b_g gives dR~ Exp(Jr(J_Rg db_g) J_Rg d), hence
       dr_theta/db_g,i = -Jr^-1(r) E^T Jr(J_Rg db_g) J_Rg.
     - dp~ and dv~ are linear in the biases: dr_p/db_i = -dp_db, dr_v/db_i = -dv_db;
       dr_p/dv_i = -R_i^T dt, dr_v/dv_i = -R_i^T, dr_v/dv_j = R_i^T.
     - the bias residuals give -I (state i) and I (state j). */
  const Vector3d r_theta = r.segment<3>(kPreR);
  const Matrix3d Jr_inv = so3::RightJacobianInverse(r_theta);
  const Matrix3d Rj = qj.toRotationMatrix();
  if (jacobians[0] != nullptr) {
    Eigen::Map<RowJac7> J(jacobians[0]);
    J.setZero();
    J.block<3, 3>(kPreP, kPos) = -Ri_t;
    J.block<3, 3>(kPreP, kRot) = so3::Hat(Ri_t * dp_world);
    J.block<3, 3>(kPreR, kRot) = -Jr_inv * Rj.transpose() * Ri_t.transpose();
    J.block<3, 3>(kPreV, kRot) = so3::Hat(Ri_t * dv_world);
    J.leftCols<6>() = sqrt_info_ * J.leftCols<6>();
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<RowJac9> J(jacobians[1]);
    J.setZero();
    const Vector3d c = pre.dR_dbg() * dbg;
    J.block<3, 3>(kPreP, 0) = -Ri_t * dt;
    J.block<3, 3>(kPreP, 3) = -pre.dp_dba();
    J.block<3, 3>(kPreP, 6) = -pre.dp_dbg();
    J.block<3, 3>(kPreR, 6) =
        -Jr_inv * so3::Exp(r_theta).transpose() * so3::RightJacobian(c) * pre.dR_dbg();
    J.block<3, 3>(kPreV, 0) = -Ri_t;
    J.block<3, 3>(kPreV, 3) = -pre.dv_dba();
    J.block<3, 3>(kPreV, 6) = -pre.dv_dbg();
    J.block<3, 3>(kPreBa, 3) = -Matrix3d::Identity();
    J.block<3, 3>(kPreBg, 6) = -Matrix3d::Identity();
    J = sqrt_info_ * J;
  }
  if (jacobians[2] != nullptr) {
    Eigen::Map<RowJac7> J(jacobians[2]);
    J.setZero();
    J.block<3, 3>(kPreP, kPos) = Ri_t;
    J.block<3, 3>(kPreR, kRot) = Jr_inv;
    J.leftCols<6>() = sqrt_info_ * J.leftCols<6>();
  }
  if (jacobians[3] != nullptr) {
    Eigen::Map<RowJac9> J(jacobians[3]);
    J.setZero();
    J.block<3, 3>(kPreV, 0) = Ri_t;
    J.block<3, 3>(kPreBa, 3) = Matrix3d::Identity();
    J.block<3, 3>(kPreBg, 6) = Matrix3d::Identity();
    J = sqrt_info_ * J;
  }
  if (tilted && jacobians[4] != nullptr) {
    // g enters r_p as -R_i^T g dt^2 / 2 and r_v as -R_i^T g dt.
    const Eigen::Matrix<double, 3, 2> dg = TiltedGravityJacobian(theta, pre.noise().gravity);
    Eigen::Matrix<double, 15, kGravityTiltSize> J = Eigen::Matrix<double, 15, 2>::Zero();
    J.block<3, 2>(kPreP, 0) = -0.5 * dt * dt * Ri_t * dg;
    J.block<3, 2>(kPreV, 0) = -dt * Ri_t * dg;
    Eigen::Map<Eigen::Matrix<double, 15, kGravityTiltSize, Eigen::RowMajor>> out(jacobians[4]);
    out = sqrt_info_ * J;
  }
  return true;
}

}  // namespace ealio::factors
