// A wider basin of convergence for the LiDAR-only mode. Without an IMU the constant-velocity
// guess of a hand-held scanner at 2 Hz can be 20 deg and half a metre from the scan's pose, far
// outside what the map's 0.5 m neighbourhoods can pull in. The scan is first registered against
// a coarse copy of the map (voxels, search radii and outlier distances all `scale` times
// larger), then, from there, against the map itself as usual.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "factors/pose_prior_factor.h"
#include "lio/odometry_params.h"
#include "lio/sliding_window.h"
#include "mapping/voxel_map.h"

namespace ealio::lio {

class CoarseAlignment {
 public:
  // `params` are the fine level's; `scale` > 1. Throws std::invalid_argument otherwise.
  CoarseAlignment(const OdometryParams& params, double scale, ThreadPool* pool);

  // Moves *T_world_body to the scan's registration against the coarse map (unchanged while
  // that map is empty or the scan finds too few correspondences in it).
  void Align(const BodyScan& scan, int max_rounds, factors::PosePriorFactor* prior,
             Eigen::Isometry3d* T_world_body) const;
  // The points the map took, in the world frame, measured from `origin` (the sensor's world
  // position).
  void Insert(const std::vector<Eigen::Vector3d>& points_world, const Eigen::Vector3d& origin) {
    map_.Insert(points_world, origin, mapping::RangeTrade::kRefused);
  }

 private:
  static OdometryParams Coarse(const OdometryParams& params, double scale);

  OdometryParams params_;
  mapping::VoxelMap map_;
  SlidingWindowEstimator estimator_;
};

}  // namespace ealio::lio
