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
//
// A condition number is scale-free: it cannot tell a direction the scene constrains a little
// from one it does not constrain at all, whose information is only what the noise of the
// plane fits puts there. Facing a blank wall the translation along it has kappa 20-45 on the
// study suite, as in a structured garden, but its information is what the fits' range noise
// alone would give (mapping::PlaneTarget::normal_noise). A direction whose information is no
// more than that is weak too (max_noise_share).
#pragma once

#include <optional>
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
  // The weakest direction of the point-to-plane information is weak when the information its
  // fits' range noise alone would give along it is at least this share of what it has, and
  // stays so until below half of it (0: off). The estimator's mask only; imu_trust ignores it.
  double max_noise_share = 0.0;
};

// Throws std::invalid_argument unless 1 < release_condition <= max_condition, both finite, and
// max_noise_share is finite and >= 0.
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

// Along the weakest eigenvector d of the information H (3x3, symmetric), d^T N d / d^T H d for
// the information N that noise alone would give; NaN when N is zero or H has none along d.
// `direction`, if given, receives d.
double NoiseShare(const Eigen::Matrix3d& H, const Eigen::Matrix3d& N,
                  Eigen::Vector3d* direction = nullptr);

// That d (a reproducible sign) when its noise share is at least params.max_noise_share, or at
// least half of it for a direction within about 8 degrees of one of `previous`; none when
// max_noise_share is 0 or the share unknown.
std::optional<Eigen::Vector3d> NoiseWeakDirection(const Eigen::Matrix3d& H,
                                                  const Eigen::Matrix3d& N,
                                                  const std::vector<Eigen::Vector3d>& previous,
                                                  const WeakDirectionParams& params);

// Appends d to `directions` unless one of them is within about 8 degrees of it.
void AddDirection(const Eigen::Vector3d& d, std::vector<Eigen::Vector3d>* directions);

}  // namespace ealio::lio
