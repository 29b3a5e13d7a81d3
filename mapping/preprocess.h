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
  // A point whose range jumps by more than this (m) against the mean of its two neighbours on
  // its laser line (the second difference of the range along the line) is not on a surface
  // at the sensor's resolution: foliage, where each beam meets a leaf at another depth, or a
  // silhouette's edge. Such points, and returns with no neighbour on their line, are dropped
  // before downsampling (lio/, where the lines are; see RoughAlongLines). 0 keeps every point.
  double max_line_jitter = 0.0;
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

// For each point of `scan`, 1 where its range is rough along its laser line (see
// PreprocessParams::max_line_jitter), else 0. The neighbours of a point are the previous and
// the next point of the same line (LidarPoint::line) in the scan's order, closer in time than
// twice the scan's median step between them. A point is rough where the second difference of
// the range at it exceeds max_jitter (the first difference where it has one neighbour; a
// point without both is always rough).
std::vector<std::uint8_t> RoughAlongLines(const LidarScan& scan, double max_jitter);

// Removes from `points` (one per point of `scan`, in its order) those RoughAlongLines marks.
void DropRoughAlongLines(const LidarScan& scan, double max_jitter,
                         std::vector<Eigen::Vector3d>* points);

}  // namespace ealio::mapping
