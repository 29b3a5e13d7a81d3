// The translation directions a scan's LiDAR residuals hardly constrain, and what the estimator
// does about them (issue of false information along unobservable directions).
//
// In a uniform tunnel the walls fix two translation directions and the axis is left to the
// IMU. The LiDAR residuals still carry a little information along the axis (corner plane fits,
// voxel means), and summed over thousands of points it outweighs the IMU: the position is
// pinned to the map and the accelerometer bias absorbs the motion. A direction whose share of
// the translation block's information is below 1 / max_condition (the condition number the
// map gate uses) is masked out of the LiDAR residuals (factors::TranslationMask), so along it
// the state comes from the IMU alone.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace ealio::lio {

struct WeakDirectionParams {
  bool enabled = false;
  // An eigen-direction of H_tt with an eigenvalue below lambda_max / max_condition is weak.
  double max_condition = 100.0;
  // Hysteresis: a direction masked at the previous scan stays masked until its information
  // d^T H_tt d exceeds lambda_max / release_condition. Without it a scan now and then whose
  // condition number dips below max_condition (a corner fit more) lets the full LiDAR
  // information back in for one scan, and that one scan pins the state again.
  double release_condition = 10.0;
};

// Throws std::invalid_argument unless 1 < release_condition <= max_condition, both finite.
void Validate(const WeakDirectionParams& params);

// The unit eigenvectors (world frame) of the symmetric 3x3 translation block H_tt whose
// eigenvalues are below lambda_max / max_condition, weakest first; none for an all-zero block
// (nothing to mask: no LiDAR information at all) or a non-finite one.
std::vector<Eigen::Vector3d> WeakTranslationDirections(const Eigen::Matrix3d& H_tt,
                                                       const WeakDirectionParams& params);

// The same, plus each of `previous` (unit, the last scan's masked directions) that is not yet
// released (see release_condition) and not already among the new ones.
std::vector<Eigen::Vector3d> WeakTranslationDirections(const Eigen::Matrix3d& H_tt,
                                                       const std::vector<Eigen::Vector3d>& previous,
                                                       const WeakDirectionParams& params);

}  // namespace ealio::lio
