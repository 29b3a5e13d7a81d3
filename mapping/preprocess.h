// Per-scan preprocessing: NaN removal, range (blind) filtering, voxel-grid downsampling to
// centroids, and the surface covariance of each centroid from its neighbouring centroids
// (iG-LIO's voxel-based surface covariance estimator, VSCE).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "core/parallel.h"
#include "core/types.h"

namespace ealio::mapping {

struct PreprocessParams {
  // Every k-th point of a scan is used, before undistortion (FAST-LIO's and iG-LIO's
  // point_filter_num); 1 keeps them all. Applied by lio/ (ThinScan), where the raw scan is.
  int point_stride = 1;
  double min_range = 0.5;    // m; closer returns (the blind zone: the platform) are dropped
  double max_range = 150.0;  // m
  double voxel_size = 0.5;   // m, edge of the downsampling grid
  bool estimate_covariance = true;
  // VSCE: a centroid gets a covariance when the 3x3x3 block of grid cells around it holds at
  // least this many centroids (itself included).
  int min_neighbors = 6;
  // Eigenvalues (ascending) of the regularised covariance, as VoxelMapParams.
  Eigen::Vector3d plane_eigenvalues{1e-3, 1.0, 1.0};
};

struct PreprocessStats {
  int input = 0;
  int non_finite = 0;    // NaN or infinite coordinates: dropped
  int out_of_range = 0;  // range < min_range or > max_range: dropped
  int filtered = 0;      // points left after both filters
  int downsampled = 0;   // centroids
  int with_covariance = 0;
};

struct PreprocessedScan {
  // The finite, in-range points, in input order (the cloud normals are estimated from).
  std::vector<Eigen::Vector3d> filtered;
  // One centroid per occupied grid cell, in cell-key order (deterministic).
  std::vector<Eigen::Vector3d> points;
  // Per centroid: whether VSCE found enough neighbours, the sample covariance of those
  // neighbouring centroids, and its plane-like regularisation (what GICP uses). Identity
  // where has_covariance is 0.
  std::vector<std::uint8_t> has_covariance;
  std::vector<Eigen::Matrix3d> covariances;
  std::vector<Eigen::Matrix3d> regularized_covariances;
  PreprocessStats stats;
};

// Work on the filtered points that can run beside the downsampling (the normals' grid).
using FilteredPointsTask = std::function<void(const std::vector<Eigen::Vector3d>& filtered)>;

// Throws MappingError if a parameter is out of range. Ranges are measured from the origin of
// the points' frame (the sensor). The covariances are shared among the threads of `pool`
// (none: the caller's alone), with the same results; `alongside`, if given, runs on the
// filtered points while another thread downsamples them.
PreprocessedScan Preprocess(const std::vector<Eigen::Vector3d>& points_sensor,
                            const PreprocessParams& params = PreprocessParams(),
                            ThreadPool* pool = nullptr, const FilteredPointsTask& alongside = {});

// The centroids of the occupied cells of a grid of `voxel_size` over `points`, in the grid's
// key order (non-finite points left out): Preprocess's downsampling alone, without its range
// filter or covariances. Throws MappingError on a non-positive or non-finite voxel size.
std::vector<Eigen::Vector3d> VoxelCentroids(const std::vector<Eigen::Vector3d>& points,
                                            double voxel_size);

// The scan's points as doubles, in order.
std::vector<Eigen::Vector3d> ScanPoints(const LidarScan& scan);

}  // namespace ealio::mapping
