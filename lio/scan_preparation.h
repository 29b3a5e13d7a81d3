// Turns an undistorted scan into what the estimator matches: downsampled centroids with their
// surface covariances (VSCE) and their multi-radius normals, in the IMU (body) frame.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "core/types.h"
#include "lio/sliding_window.h"
#include "mapping/normals.h"
#include "mapping/preprocess.h"

namespace ealio::lio {

struct PreparedScan {
  BodyScan body;
  // The finite, in-range points at full resolution, body frame: what enters the map, so that
  // even a map made of one scan holds enough points per voxel for planes and covariances.
  std::vector<Eigen::Vector3d> map_points;
  mapping::PreprocessStats stats;
  int stable_normals = 0;
};

// Points 0, k, 2k, ... of `scan` (its times kept): the scan preprocess.point_stride makes.
LidarScan ThinScan(const LidarScan& scan, int stride);

class ScanPreparation {
 public:
  // `pool` (may be null: the caller's thread alone) shares each scan's points among its threads
  // and must outlive this object.
  ScanPreparation(const mapping::PreprocessParams& preprocess, const mapping::NormalParams& normals,
                  const Eigen::Isometry3d& T_imu_lidar, ThreadPool* pool = nullptr);

  // `points_lidar_end`: the scan's points in the LiDAR frame at the scan end time. Normals are
  // estimated only when `with_normals` (the angle residual needs them; the baseline does not).
  PreparedScan Prepare(double time, const std::vector<Eigen::Vector3d>& points_lidar_end,
                       bool with_normals) const;

 private:
  mapping::PreprocessParams preprocess_;
  mapping::MultiRadiusNormalEstimator normals_;
  Eigen::Isometry3d T_imu_lidar_;
  ThreadPool* pool_;
};

}  // namespace ealio::lio
