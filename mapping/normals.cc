#include "mapping/normals.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "mapping/covariance.h"
#include "mapping/mapping_error.h"

namespace ealio::mapping {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Queries per chunk of a parallel loop: tens of microseconds of work, against a few for
// handing a chunk to a thread.
constexpr std::size_t kQueriesPerChunk = 64;

void Validate(const NormalParams& p) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw MappingError("NormalParams: " + what);
  };
  const int n = static_cast<int>(p.radii.size());
  require(n >= 1 && n <= kMaxNormalRadii, "radii must hold 1 to " +
                                              std::to_string(kMaxNormalRadii) + " values, got " +
                                              std::to_string(n));
  for (int i = 0; i < n; ++i) {
    require(std::isfinite(p.radii[i]) && p.radii[i] > 0.0, "radii must be positive and finite");
    require(i == 0 || p.radii[i] > p.radii[i - 1], "radii must be strictly ascending");
  }
  require(p.min_neighbors >= 3, "min_neighbors must be >= 3");
  require(std::isfinite(p.max_angle_deg) && p.max_angle_deg >= 0.0 && p.max_angle_deg <= 90.0,
          "max_angle_deg must be in [0, 90]");
  require(std::isfinite(p.min_planarity) && p.min_planarity >= 0.0 && p.min_planarity <= 1.0,
          "min_planarity must be in [0, 1]");
}

}  // namespace

MultiRadiusNormalEstimator::MultiRadiusNormalEstimator(const NormalParams& params)
    : params_(params) {
  Validate(params_);
  cos_max_angle_ = std::cos(params_.max_angle_deg * kPi / 180.0);
}

std::vector<MultiRadiusNormal> MultiRadiusNormalEstimator::ComputeStable(
    const std::vector<Eigen::Vector3d>& queries, const std::vector<Eigen::Vector3d>& cloud,
    const Eigen::Vector3d& viewpoint, ThreadPool* pool) const {
  return ComputeStable(queries, PointGrid(cloud, max_radius()), viewpoint, pool);
}

std::vector<MultiRadiusNormal> MultiRadiusNormalEstimator::ComputeStable(
    const std::vector<Eigen::Vector3d>& queries, const PointGrid& grid,
    const Eigen::Vector3d& viewpoint, ThreadPool* pool) const {
  std::vector<MultiRadiusNormal> out(queries.size());
  ParallelFor(pool, queries.size(), kQueriesPerChunk, [&](std::size_t i) {
    // The smallest region is already in out[i]: only the larger ones are left to fit.
    if (SmallestRegionIsPlanar(queries[i], grid, viewpoint, &out[i])) {
      FillRegionsFrom(1, queries[i], grid, viewpoint, &out[i]);
    }
  });
  return out;
}

bool MultiRadiusNormalEstimator::SmallestRegionIsPlanar(const Eigen::Vector3d& query,
                                                        const PointGrid& grid,
                                                        const Eigen::Vector3d& viewpoint,
                                                        MultiRadiusNormal* out) const {
  *out = MultiRadiusNormal();
  out->num_radii = static_cast<int>(params_.radii.size());
  if (!query.allFinite()) return false;
  // The cells of the smaller cube are visited in the same order as by ComputeOne, so the
  // region's sums, and the verdict, are the same.
  const double r2 = params_.radii[0] * params_.radii[0];
  MomentSums sums(query);
  grid.ForEachInCube(query, params_.radii[0], [&](std::int32_t j) {
    const Eigen::Vector3d& p = grid.point(j);
    if ((p - query).squaredNorm() <= r2) sums.Add(p);
  });
  FillRegion(sums, query, viewpoint, &out->regions[0]);
  return out->regions[0].valid && out->regions[0].planarity >= params_.min_planarity;
}

void MultiRadiusNormalEstimator::FillRegion(const MomentSums& sums, const Eigen::Vector3d& query,
                                            const Eigen::Vector3d& viewpoint,
                                            RadiusNormal* region) const {
  region->num_neighbors = sums.count();
  if (region->num_neighbors < params_.min_neighbors) return;
  const SurfaceShape shape = AnalyzeCovariance(sums.Covariance(), /*fast=*/true);
  region->valid = true;
  region->planarity = shape.planarity;
  const bool away = shape.normal.dot(viewpoint - query) < 0.0;
  region->normal = away ? Eigen::Vector3d(-shape.normal) : shape.normal;
}

std::vector<MultiRadiusNormal> MultiRadiusNormalEstimator::Compute(
    const std::vector<Eigen::Vector3d>& queries, const std::vector<Eigen::Vector3d>& cloud,
    const Eigen::Vector3d& viewpoint) const {
  const PointGrid grid(cloud, max_radius());
  std::vector<MultiRadiusNormal> out(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) out[i] = ComputeOne(queries[i], grid, viewpoint);
  return out;
}

MultiRadiusNormal MultiRadiusNormalEstimator::ComputeOne(const Eigen::Vector3d& query,
                                                         const PointGrid& grid,
                                                         const Eigen::Vector3d& viewpoint) const {
  MultiRadiusNormal out;
  out.num_radii = static_cast<int>(params_.radii.size());
  if (!query.allFinite()) return out;
  FillRegionsFrom(0, query, grid, viewpoint, &out);
  return out;
}

void MultiRadiusNormalEstimator::FillRegionsFrom(int first, const Eigen::Vector3d& query,
                                                 const PointGrid& grid,
                                                 const Eigen::Vector3d& viewpoint,
                                                 MultiRadiusNormal* out) const {
  const int n = out->num_radii;
  std::array<double, kMaxNormalRadii> r2;
  std::array<MomentSums, kMaxNormalRadii> sums;
  for (int k = first; k < n; ++k) {
    r2[k] = params_.radii[k] * params_.radii[k];
    sums[k] = MomentSums(query);
  }
  // One pass over the grid neighbourhood feeds every region (the radii are ascending).
  grid.ForEachInCube(query, max_radius(), [&](std::int32_t j) {
    const Eigen::Vector3d& p = grid.point(j);
    const double d2 = (p - query).squaredNorm();
    for (int k = n - 1; k >= first && d2 <= r2[k]; --k) sums[k].Add(p);
  });
  for (int k = first; k < n; ++k) FillRegion(sums[k], query, viewpoint, &out->regions[k]);
  Classify(out);
}

void MultiRadiusNormalEstimator::Classify(MultiRadiusNormal* out) const {
  out->valid = true;
  out->min_planarity = 1.0;
  double min_cos = 1.0;
  for (int k = 0; k < out->num_radii; ++k) {
    const RadiusNormal& a = out->regions[k];
    if (!a.valid) {
      out->valid = false;
      continue;
    }
    out->min_planarity = std::min(out->min_planarity, a.planarity);
    for (int l = 0; l < k; ++l) {
      if (out->regions[l].valid) {
        min_cos = std::min(min_cos, std::abs(a.normal.dot(out->regions[l].normal)));
      }
    }
  }
  if (!out->valid) {
    out->min_planarity = 0.0;
    return;
  }
  out->max_angle = std::acos(std::clamp(min_cos, 0.0, 1.0));
  out->normal = out->regions[out->num_radii - 1].normal;
  out->is_stable_plane = min_cos >= cos_max_angle_ && out->min_planarity >= params_.min_planarity;
}

}  // namespace ealio::mapping
