// A prior on one pose, for the LiDAR-only mode's constant-velocity motion model (the factor the
// IMU preintegration is replaced by):
//   e = [(p - p0) / sigma_p ; Log(R0^T R) / sigma_r]
// Along the directions the scan constrains, the LiDAR outweighs it; along those it does not
// (a corridor's axis) the pose keeps the motion model's prediction instead of drifting free.
#pragma once

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/pose.h"

namespace ealio::factors {

class PosePriorFactor final : public ceres::SizedCostFunction<6, kPoseSize> {
 public:
  // Throws std::invalid_argument unless both sigmas (m, rad) are finite and positive.
  PosePriorFactor(const Eigen::Vector3d& p0, const Eigen::Quaterniond& q0, double sigma_p,
                  double sigma_r);

  // Residual rows in the pose tangent's order: translation, then rotation.
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d p0_;
  Eigen::Quaterniond q0_inverse_;
  double inv_sigma_p_;
  double inv_sigma_r_;
};

}  // namespace ealio::factors
