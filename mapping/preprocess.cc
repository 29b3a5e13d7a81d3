#include "mapping/preprocess.h"

#include <cmath>
#include <optional>
#include <string>

#include "mapping/covariance.h"
#include "mapping/mapping_error.h"
#include "mapping/point_grid.h"

namespace ealio::mapping {
namespace {

// Centroids per chunk of a parallel loop (about 20 us of work).
constexpr std::size_t kCentroidsPerChunk = 128;

void Validate(const PreprocessParams& p) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw MappingError("PreprocessParams: " + what);
  };
  require(std::isfinite(p.min_range) && p.min_range >= 0.0, "min_range must be >= 0");
  require(!std::isnan(p.max_range) && p.max_range > p.min_range, "max_range must exceed min_range");
  require(std::isfinite(p.voxel_size) && p.voxel_size > 0.0, "voxel_size must be positive");
  require(p.min_neighbors >= 3,
          "min_neighbors must be >= 3, got " + std::to_string(p.min_neighbors));
  require(p.plane_eigenvalues.allFinite() && p.plane_eigenvalues.minCoeff() > 0.0,
          "plane_eigenvalues must be positive and finite");
}

std::vector<Eigen::Vector3d> Filter(const std::vector<Eigen::Vector3d>& in,
                                    const PreprocessParams& params, PreprocessStats* stats) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(in.size());
  const double min2 = params.min_range * params.min_range;
  const double max2 = params.max_range * params.max_range;
  for (const Eigen::Vector3d& p : in) {
    if (!p.allFinite()) {
      ++stats->non_finite;
      continue;
    }
    const double r2 = p.squaredNorm();
    if (r2 < min2 || r2 > max2) {
      ++stats->out_of_range;
      continue;
    }
    out.push_back(p);
  }
  return out;
}

// The mean of a cell's points, summed relative to its first point (as MomentSums::Mean, without
// the second moments a centroid does not need).
Eigen::Vector3d CellMean(const PointGrid& grid, int c) {
  const Eigen::Vector3d anchor = grid.point(*grid.cell_begin(c));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const std::int32_t* it = grid.cell_begin(c); it != grid.cell_end(c); ++it) {
    sum += grid.point(*it) - anchor;
  }
  return anchor + sum / grid.cell_count(c);
}

// The centroids of every cell of `grid`, in its key order.
std::vector<Eigen::Vector3d> CellCentroids(const PointGrid& grid) {
  std::vector<Eigen::Vector3d> out(grid.num_cells());
  for (int c = 0; c < grid.num_cells(); ++c) out[c] = CellMean(grid, c);
  return out;
}

// VSCE for centroid `c`: the covariance of the centroids of the 3x3x3 block around its cell.
// Centroid c is the mean of the points of cell c of `grid`.
void EstimateCovariance(const PointGrid& grid, int c, const PreprocessParams& params,
                        PreprocessedScan* scan) {
  MomentSums sums(scan->points[c]);
  grid.ForEachNeighborCell(scan->points[c], [&](int j) { sums.Add(scan->points[j]); });
  const int n = sums.count();
  if (n < params.min_neighbors) return;
  const Eigen::Matrix3d cov = sums.Covariance() * (static_cast<double>(n) / (n - 1));
  scan->has_covariance[c] = 1;
  scan->covariances[c] = cov;
  scan->regularized_covariances[c] =
      RegularizeCovariance(AnalyzeCovariance(cov, /*fast=*/true), params.plane_eigenvalues);
}

// The centroids of the occupied cells of `grid` (the filtered points'), into `scan`.
void Downsample(const PointGrid& grid, PreprocessedScan* scan) {
  scan->points = CellCentroids(grid);
  scan->stats.downsampled = static_cast<int>(scan->points.size());
  const std::size_t m = scan->points.size();
  scan->has_covariance.assign(m, 0);
  scan->covariances.assign(m, Eigen::Matrix3d::Identity());
  scan->regularized_covariances.assign(m, Eigen::Matrix3d::Identity());
}

}  // namespace

PreprocessedScan Preprocess(const std::vector<Eigen::Vector3d>& points_sensor,
                            const PreprocessParams& params, ThreadPool* pool,
                            const FilteredPointsTask& alongside) {
  Validate(params);
  PreprocessedScan scan;
  scan.stats.input = static_cast<int>(points_sensor.size());
  scan.filtered = Filter(points_sensor, params, &scan.stats);
  scan.stats.filtered = static_cast<int>(scan.filtered.size());
  // Building a grid is sequential work: the other task gets the second thread.
  std::optional<PointGrid> raw_grid;
  ParallelFor(pool, alongside ? 2 : 1, 1, [&](std::size_t task) {
    if (task == 0) {
      raw_grid.emplace(scan.filtered, params.voxel_size);
      Downsample(*raw_grid, &scan);
    } else {
      alongside(scan.filtered);
    }
  });
  if (params.estimate_covariance) {
    // The neighbours are found through the cells of the raw points, each the home of one
    // centroid: no grid over the centroids (whose rounding could even move one into the
    // next cell) is needed.
    ParallelFor(pool, scan.points.size(), kCentroidsPerChunk, [&](std::size_t c) {
      EstimateCovariance(*raw_grid, static_cast<int>(c), params, &scan);
    });
    for (std::uint8_t has : scan.has_covariance) scan.stats.with_covariance += has;
  }
  return scan;
}

std::vector<Eigen::Vector3d> VoxelCentroids(const std::vector<Eigen::Vector3d>& points,
                                            double voxel_size) {
  return CellCentroids(PointGrid(points, voxel_size));
}

std::vector<Eigen::Vector3d> ScanPoints(const LidarScan& scan) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(scan.points.size());
  for (const LidarPoint& p : scan.points) out.push_back(p.p_lidar.cast<double>());
  return out;
}

}  // namespace ealio::mapping
