// Multi-radius surface normals: the paper's "local normal-vector constraints" (Sec. I, III-B)
// estimate the surface normal of a scan point within regions of several radii centred on the
// same point. Where the normals agree and every region is planar, the surface is stably
// planar and the angle residual of Eq. (3) is worth using; elsewhere (edges, corners, poles,
// vegetation) it is not.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/parallel.h"
#include "mapping/covariance.h"
#include "mapping/point_grid.h"

namespace ealio::mapping {

constexpr int kMaxNormalRadii = 4;

struct NormalParams {
  std::vector<double> radii = {0.5, 1.0};  // m, 1 to kMaxNormalRadii of them
  int min_neighbors = 6;                   // points a region needs for a normal
  double max_angle_deg = 10.0;             // largest allowed angle between the regions' normals
  double min_planarity = 0.9;              // every region's 1 - l_min / l_mid at least
};

struct RadiusNormal {
  bool valid = false;  // enough neighbours
  int num_neighbors = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, towards the viewpoint
  double planarity = 0.0;
};

struct MultiRadiusNormal {
  std::array<RadiusNormal, kMaxNormalRadii> regions;  // in the order of NormalParams::radii
  int num_radii = 0;
  bool valid = false;      // every region valid
  double max_angle = 0.0;  // rad, largest angle between two regions' normal lines (sign-free)
  double min_planarity = 0.0;
  bool is_stable_plane = false;  // valid, max_angle and min_planarity within the thresholds
  // The normal of the largest region (the least noisy), unit, towards the viewpoint.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

class MultiRadiusNormalEstimator {
 public:
  // Throws MappingError on an empty, unsorted, non-positive or too long radii list, or
  // another parameter out of range. Radii are used in ascending order.
  explicit MultiRadiusNormalEstimator(const NormalParams& params = NormalParams());

  // Normals at `queries` (e.g. a scan's downsampled points) from the points of `cloud` (e.g.
  // the scan's filtered points), oriented towards `viewpoint` (the sensor, same frame).
  // Non-finite queries give an invalid result.
  std::vector<MultiRadiusNormal> Compute(
      const std::vector<Eigen::Vector3d>& queries, const std::vector<Eigen::Vector3d>& cloud,
      const Eigen::Vector3d& viewpoint = Eigen::Vector3d::Zero()) const;

  // As Compute, with the same is_stable_plane and normal, but a query whose smallest region
  // has too few neighbours or is not planar is returned after that region alone (valid false,
  // the larger regions empty): they could not make it stable. Most of a scan of foliage is
  // settled by the smallest region, at a fraction of the cost of the largest. The queries are
  // shared among the threads of `pool` (none: the caller's alone), with the same results.
  std::vector<MultiRadiusNormal> ComputeStable(
      const std::vector<Eigen::Vector3d>& queries, const std::vector<Eigen::Vector3d>& cloud,
      const Eigen::Vector3d& viewpoint = Eigen::Vector3d::Zero(), ThreadPool* pool = nullptr) const;
  // The same against a prebuilt grid of the cloud (cell size about max_radius() is fastest).
  std::vector<MultiRadiusNormal> ComputeStable(const std::vector<Eigen::Vector3d>& queries,
                                               const PointGrid& grid,
                                               const Eigen::Vector3d& viewpoint,
                                               ThreadPool* pool = nullptr) const;

  // One query against a prebuilt grid of the cloud (any cell size is correct; about the
  // largest radius is fastest). Allocates nothing.
  MultiRadiusNormal ComputeOne(const Eigen::Vector3d& query, const PointGrid& grid,
                               const Eigen::Vector3d& viewpoint) const;

  double max_radius() const { return params_.radii.back(); }
  const NormalParams& params() const { return params_; }

 private:
  void Classify(MultiRadiusNormal* out) const;
  // The smallest region of `query` into out->regions[0]; true if it could be stable.
  bool SmallestRegionIsPlanar(const Eigen::Vector3d& query, const PointGrid& grid,
                              const Eigen::Vector3d& viewpoint, MultiRadiusNormal* out) const;
  // Regions first..num_radii-1 of `query` into `out` (the smaller ones already there), then
  // the verdict over all of them.
  void FillRegionsFrom(int first, const Eigen::Vector3d& query, const PointGrid& grid,
                       const Eigen::Vector3d& viewpoint, MultiRadiusNormal* out) const;
  void FillRegion(const MomentSums& sums, const Eigen::Vector3d& query,
                  const Eigen::Vector3d& viewpoint, RadiusNormal* region) const;

  NormalParams params_;
  double cos_max_angle_;
};

}  // namespace ealio::mapping
