// The degeneracy of a recorded sequence at given poses: each scan prepared as the pipeline
// prepares it, matched against the map of its predecessors at its own pose, assessed by the
// degeneracy stage (eqs. 8-15) and then laid into the map at that pose. It is what the pipeline
// would read at a perfectly converged solve, for recordings that come with poses but no IMU
// (apps/ealio_scan_degeneracy.cc). Nothing is gated: every scan enters the map.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "degeneracy/degeneracy_score.h"
#include "lio/odometry_params.h"
#include "lio/scan_preparation.h"
#include "lio/sliding_window.h"
#include "mapping/voxel_map.h"

namespace ealio::lio {

struct PoseDegeneracyResult {
  double time = 0.0;
  int points_downsampled = 0;
  int point_to_plane = 0;  // correspondences of each type
  int angle = 0;
  int gicp = 0;
  bool assessed = false;  // false: the first scan, or too few correspondences
  degeneracy::DegeneracyAssessment assessment;
};

class PoseDegeneracy {
 public:
  // Throws std::invalid_argument (or a module's error) for parameters out of range.
  explicit PoseDegeneracy(const OdometryParams& params);

  // `points_lidar`: the scan's points (already motion-corrected) in the LiDAR frame;
  // `T_world_lidar` its pose. Throws degeneracy::DegeneracyError if the Hessian is not finite.
  PoseDegeneracyResult Add(double time, const std::vector<Eigen::Vector3d>& points_lidar,
                           const Eigen::Isometry3d& T_world_lidar);

  const mapping::VoxelMap& map() const { return map_; }

 private:
  OdometryParams params_;
  ScanPreparation preparation_;
  SlidingWindowEstimator estimator_;  // its association and Hessian only; never solves
  mapping::VoxelMap map_;
};

}  // namespace ealio::lio
