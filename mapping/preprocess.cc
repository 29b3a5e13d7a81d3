#include "mapping/preprocess.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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

namespace {

// Each point's previous and next point on its laser line, in the scan's order (-1: none).
struct LineNeighbours {
  std::vector<std::int32_t> prev, next;
  double max_step = 0.0;  // s; a neighbour further away in time is a gap (a lost return)
};

LineNeighbours NeighboursAlongLines(const std::vector<LidarPoint>& pts) {
  LineNeighbours nb;
  nb.prev.assign(pts.size(), -1);
  nb.next.assign(pts.size(), -1);
  std::array<std::int32_t, 256> last;
  last.fill(-1);
  std::vector<double> steps;
  steps.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::int32_t& l = last[pts[i].line];
    if (l >= 0) {
      nb.prev[i] = l;
      nb.next[l] = static_cast<std::int32_t>(i);
      steps.push_back(std::abs(pts[i].time - pts[l].time));
    }
    l = static_cast<std::int32_t>(i);
  }
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    nb.max_step = 2.0 * steps[steps.size() / 2];
  }
  return nb;
}

}  // namespace

std::vector<std::uint8_t> RoughAlongLines(const LidarScan& scan, double max_jitter) {
  const std::vector<LidarPoint>& pts = scan.points;
  const std::size_t n = pts.size();
  const LineNeighbours nb = NeighboursAlongLines(pts);
  std::vector<double> range(n);
  for (std::size_t i = 0; i < n; ++i) range[i] = pts[i].p_lidar.cast<double>().norm();
  const auto near = [&](std::size_t i, std::int32_t j) {
    return j >= 0 && std::abs(pts[i].time - pts[j].time) <= nb.max_step && std::isfinite(range[j]);
  };
  // The second difference of the range at each point, or the first where the point has one
  // neighbour; a point with none is a return on no surface.
  std::vector<std::uint8_t> rough(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(range[i])) continue;  // left to the filter
    const bool a = near(i, nb.prev[i]), b = near(i, nb.next[i]);
    double jump = std::numeric_limits<double>::infinity();
    if (a && b) {
      jump = std::abs(range[nb.prev[i]] - 2.0 * range[i] + range[nb.next[i]]);
    } else if (a || b) {
      jump = std::abs(range[i] - range[a ? nb.prev[i] : nb.next[i]]);
    }
    rough[i] = jump > max_jitter ? 1 : 0;
  }
  return rough;
}

void DropRoughAlongLines(const LidarScan& scan, double max_jitter,
                         std::vector<Eigen::Vector3d>* points) {
  const std::vector<std::uint8_t> rough = RoughAlongLines(scan, max_jitter);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points->size(); ++i) {
    if (!rough[i]) (*points)[kept++] = (*points)[i];
  }
  points->resize(kept);
}

std::vector<Eigen::Vector3d> ScanPoints(const LidarScan& scan) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(scan.points.size());
  for (const LidarPoint& p : scan.points) out.push_back(p.p_lidar.cast<double>());
  return out;
}

}  // namespace ealio::mapping
