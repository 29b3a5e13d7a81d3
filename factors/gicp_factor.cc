#include "factors/gicp_factor.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "core/so3.h"

namespace ealio::factors {

namespace {

void CheckInputs(const Eigen::Vector3d& p_body, const Eigen::Matrix3d& cov_body,
                 const Eigen::Vector3d& mu_map, const Eigen::Matrix3d& cov_map,
                 const Eigen::Matrix3d& R_world_imu_lin, const GicpParams& params) {
  if (!p_body.allFinite() || !cov_body.allFinite() || !mu_map.allFinite() || !cov_map.allFinite() ||
      !R_world_imu_lin.allFinite()) {
    throw std::invalid_argument("GicpTerm: non-finite point, mean, covariance or rotation");
  }
  if (!(params.weight >= 0.0) || !std::isfinite(params.weight) || !(params.epsilon >= 0.0)) {
    throw std::invalid_argument("GicpTerm: weight and epsilon must be finite and >= 0");
  }
}

// Sigma_map + R0 Sigma_scan R0^T + eps I, symmetrised.
Eigen::Matrix3d CombinedCovariance(const Eigen::Matrix3d& cov_body, const Eigen::Matrix3d& cov_map,
                                   const Eigen::Matrix3d& R_world_imu_lin,
                                   const GicpParams& params) {
  const Eigen::Matrix3d cov = cov_map + R_world_imu_lin * cov_body * R_world_imu_lin.transpose() +
                              params.epsilon * Eigen::Matrix3d::Identity();
  return 0.5 * (cov + cov.transpose());
}

}  // namespace

GicpTerm GicpTerm::Create(const Eigen::Vector3d& p_body, const Eigen::Matrix3d& cov_body,
                          const Eigen::Vector3d& mu_map, const Eigen::Matrix3d& cov_map,
                          const Eigen::Matrix3d& R_world_imu_lin, const GicpParams& params) {
  CheckInputs(p_body, cov_body, mu_map, cov_map, R_world_imu_lin, params);
  const Eigen::Matrix3d cov = CombinedCovariance(cov_body, cov_map, R_world_imu_lin, params);
  // Information = cov^-1 = L^T L with L = chol(cov^-1)^T, computed once here, not per Evaluate.
  const Eigen::LLT<Eigen::Matrix3d> cov_llt(cov);
  if (cov_llt.info() != Eigen::Success) {
    throw std::invalid_argument("GicpTerm: combined covariance is not positive definite");
  }
  const Eigen::Matrix3d information = cov_llt.solve(Eigen::Matrix3d::Identity());
  const Eigen::LLT<Eigen::Matrix3d> info_llt(0.5 * (information + information.transpose()));
  if (info_llt.info() != Eigen::Success || !information.allFinite()) {
    throw std::invalid_argument("GicpTerm: information is not positive definite");
  }
  GicpTerm term;
  term.p_body_ = p_body;
  term.mu_map_ = mu_map;
  term.sqrt_info_ = params.weight * Eigen::Matrix3d(info_llt.matrixU());
  return term;
}

GicpTerm GicpTerm::CreateAlongNormal(const Eigen::Vector3d& p_body, const Eigen::Matrix3d& cov_body,
                                     const Eigen::Vector3d& mu_map, const Eigen::Matrix3d& cov_map,
                                     const Eigen::Vector3d& n_map,
                                     const Eigen::Matrix3d& R_world_imu_lin,
                                     const GicpParams& params) {
  CheckInputs(p_body, cov_body, mu_map, cov_map, R_world_imu_lin, params);
  if (!n_map.allFinite() || std::abs(n_map.squaredNorm() - 1.0) > 1e-6) {
    throw std::invalid_argument("GicpTerm: the plane normal must be a finite unit vector");
  }
  const double variance =
      n_map.dot(CombinedCovariance(cov_body, cov_map, R_world_imu_lin, params) * n_map);
  if (!(variance > 0.0) || !std::isfinite(variance)) {
    throw std::invalid_argument("GicpTerm: combined covariance has no variance along the normal");
  }
  GicpTerm term;
  term.p_body_ = p_body;
  term.mu_map_ = mu_map;
  term.sqrt_info_ = (params.weight / std::sqrt(variance)) * n_map * n_map.transpose();
  return term;
}

void GicpTerm::Evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double* residual,
                        double* jacobian) const {
  const Eigen::Vector3d Rp = R * p_body_;
  Eigen::Map<Eigen::Vector3d> e(residual);
  e = sqrt_info_ * (Rp + t - mu_map_);
  if (jacobian == nullptr) return;
  // d(Rp + t)/d(dp) = I;  d(R Exp(dtheta) p)/d(dtheta) = -R [p]x.
  Eigen::Map<Eigen::Matrix<double, 3, kPoseSize, Eigen::RowMajor>> J(jacobian);
  J.block<3, 3>(0, kPos) = sqrt_info_;
  J.block<3, 3>(0, kRot) = -sqrt_info_ * R * so3::Hat(p_body_);
  J.col(6).setZero();
}

}  // namespace ealio::factors
