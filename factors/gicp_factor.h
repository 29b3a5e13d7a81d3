// The GICP residual of one scan point against one map Gaussian (the paper's e^GICP, after
// iG-LIO):  r = L (R p + t - mu),  L^T L = (Sigma_map + R0 Sigma_scan R0^T + eps I)^-1.
//
// The information is fixed at construction with the rotation R0 of the linearisation pose (the
// pipeline rebuilds the factors at each outer iteration, after re-association), so the
// residual is quadratic in the transformed point and its Jacobian needs no derivative of L.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "factors/point_factor.h"

namespace ealio::factors {

struct GicpParams {
  double epsilon = 1e-6;  // m^2, keeps the combined covariance invertible
  double weight = 1.0;    // multiplies the residual (1 = plain Mahalanobis distance)
};

class GicpTerm {
 public:
  static constexpr int kResiduals = 3;

  // p_body: the scan point in the IMU/body frame; cov_body: its covariance in that frame;
  // mu_map, cov_map: the matched Gaussian in the world frame; R_world_imu_lin: the rotation at
  // the linearisation pose. Throws std::invalid_argument on non-finite input, a negative
  // weight or a combined covariance that is not positive definite.
  static GicpTerm Create(const Eigen::Vector3d& p_body, const Eigen::Matrix3d& cov_body,
                         const Eigen::Vector3d& mu_map, const Eigen::Matrix3d& cov_map,
                         const Eigen::Matrix3d& R_world_imu_lin, const GicpParams& params = {});

  // The same residual against a planar map Gaussian, keeping only its information along the
  // plane's unit normal n_map: L = n n^T / sigma_n with sigma_n^2 = n^T Sigma n (Sigma the
  // combined covariance above). A voxel mean says where its plane is, not where along the
  // plane a scan point belongs: the full information (about 0.5 m^-2 along the plane under
  // the (1e-3, 1, 1) regularisation) pulls every scan towards the voxel grid, and in a scene
  // that does not constrain a direction (a tunnel's axis) that pull is all the LiDAR says
  // along it. Throws like Create, and on a normal that is not unit length.
  static GicpTerm CreateAlongNormal(const Eigen::Vector3d& p_body, const Eigen::Matrix3d& cov_body,
                                    const Eigen::Vector3d& mu_map, const Eigen::Matrix3d& cov_map,
                                    const Eigen::Vector3d& n_map,
                                    const Eigen::Matrix3d& R_world_imu_lin,
                                    const GicpParams& params = {});

  void Evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double* residual,
                double* jacobian) const;

  const Eigen::Matrix3d& sqrt_information() const { return sqrt_info_; }

 private:
  Eigen::Vector3d p_body_;
  Eigen::Vector3d mu_map_;
  Eigen::Matrix3d sqrt_info_;
};

using GicpFactor = PointFactor<GicpTerm>;
using GicpBatchFactor = BatchFactor<GicpTerm>;

}  // namespace ealio::factors
