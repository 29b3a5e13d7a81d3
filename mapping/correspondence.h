// Correspondence search against the VoxelMap, the hot path of every solver iteration:
//  * the GICP target of a world point: the mean and regularised covariance of a voxel among
//    the 7 nearest (the point's own and its 6 face neighbours), as iG-LIO matches;
//  * the point-to-plane target: a plane fitted to the k nearest map points within a radius,
//    accepted only if all k lie within a threshold of it (FAST-LIO's test).
// Queries only read the map (several threads may query one map that nobody is changing) and
// allocate nothing: the k nearest are kept in fixed-size arrays.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "mapping/covariance.h"
#include "mapping/voxel_map.h"

namespace ealio::mapping {

constexpr int kMaxPlaneNeighbors = 16;

enum class GicpTargetRule {
  kFirstValid,   // the first voxel with a covariance in the order own, -x, +x, -y, +y, -z, +z
  kNearestMean,  // of those 7, the voxel whose mean is nearest the point
};

struct CorrespondenceParams {
  GicpTargetRule gicp_rule = GicpTargetRule::kFirstValid;
  int plane_k = 5;  // neighbours a plane is fitted to (1 < k <= kMaxPlaneNeighbors)
  // Neighbours farther than this are not used. At most the map's voxel size: the search
  // covers the 3x3x3 voxels around the point, which holds every point within one voxel size.
  double plane_radius = 0.5;        // m
  double plane_max_residual = 0.1;  // m; every neighbour must lie this close to the plane
  // The fitted plane must agree within this angle with the plane of the voxel that holds the
  // nearest neighbour (0: no check). Five neighbours on one scan line across a corner or an
  // edge fit a plane through the line; that plane cuts the surfaces and pins the position
  // along them (measured: most of the axial information in a uniform tunnel).
  double plane_max_voxel_angle_deg = 0.0;
  // m, the LiDAR's range noise (one standard deviation). Above 0 a plane fit takes that noise,
  // which lies along each neighbour's beam, out of the neighbours' scatter before it finds the
  // normal (an errors-in-variables correction): at grazing incidence, or along a scan line, the
  // noise of a handful of points is as large as their spread across the surface and tilts a
  // plain fit towards the beams. Needs the neighbours' beam directions (a map with
  // VoxelMapParams::keep_beams, points inserted with their origin); without them, or where the
  // corrected scatter resolves no plane, the plain fit stands. 0: off.
  double range_sigma = 0.0;
};

struct GicpTarget {
  bool valid = false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // the voxel's regularised one
  double confidence = 0.0;                                   // the voxel's q_v
  const Voxel* voxel = nullptr;                              // valid until the map changes
};

// The plane n.x + offset = 0 with unit normal n.
struct PlaneTarget {
  bool valid = false;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double offset = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the neighbours
  Eigen::Vector3d nearest = Eigen::Vector3d::Zero();   // the nearest map point
  double max_residual = 0.0;  // m, largest |n.q + offset| over the neighbours
  double planarity = 0.0;     // of the neighbours, see SurfaceShape::planarity
  int num_points = 0;         // neighbours found (plane_k when valid)
  // E[dn dn^T]: what the LiDAR's range noise alone does to the fitted normal (across it, in
  // the plane), sigma_n^2 / (k lambda_j) along each in-plane axis j of the neighbours'
  // scatter, with sigma_n the noise along the normal. Zero where the noise or a neighbour's
  // beam is unknown (correspondence.range_sigma 0, a map without beams).
  Eigen::Matrix3d normal_noise = Eigen::Matrix3d::Zero();

  double SignedDistance(const Eigen::Vector3d& x) const { return normal.dot(x) + offset; }
};

class CorrespondenceSearch {
 public:
  // Keeps a reference to `map`. Throws MappingError if a parameter is out of range.
  CorrespondenceSearch(const VoxelMap& map, const CorrespondenceParams& params);

  // False (and out->valid false) when no voxel among the 7 has a covariance, or p is not
  // finite.
  bool FindGicpTarget(const Eigen::Vector3d& p_world, GicpTarget* out) const;

  // False when fewer than plane_k points lie within plane_radius, or the fit fails the
  // residual test. The normal is oriented towards `viewpoint_world` (e.g. the sensor); the
  // overload without one orients it so its largest component is positive.
  bool FindPlane(const Eigen::Vector3d& p_world, const Eigen::Vector3d& viewpoint_world,
                 PlaneTarget* out) const;
  bool FindPlane(const Eigen::Vector3d& p_world, PlaneTarget* out) const;

  // The up-to-k nearest map points within `radius` (<= the voxel size) of p, nearest first,
  // and, if `beam_codes` is given, each one's beam direction (VoxelMap::Points::beams, encoded;
  // kUnknownDirection without keep_beams). Returns how many were found.
  int FindNearest(const Eigen::Vector3d& p_world, int k, double radius,
                  std::array<Eigen::Vector3d, kMaxPlaneNeighbors>* points,
                  std::array<double, kMaxPlaneNeighbors>* squared_distances,
                  std::array<std::uint32_t, kMaxPlaneNeighbors>* beam_codes = nullptr) const;

  const CorrespondenceParams& params() const { return params_; }

 private:
  bool FitPlane(const Eigen::Vector3d& p_world, PlaneTarget* out) const;
  using Beams = std::array<Eigen::Vector3d, kMaxPlaneNeighbors>;
  // The unit beams of the first k codes; false when one is unknown.
  static bool DecodeBeams(const std::array<std::uint32_t, kMaxPlaneNeighbors>& codes, int k,
                          Beams* beams);
  // The normal of the k neighbours' scatter with their range noise (range_sigma, along
  // `beams`) taken out, or nothing when the corrected scatter resolves no plane.
  std::optional<Eigen::Vector3d> NoiseCorrectedNormal(const Beams& beams, int k,
                                                      const Eigen::Matrix3d& covariance) const;
  // PlaneTarget::normal_noise of a fit with `normal` to the k neighbours of `shape`.
  Eigen::Matrix3d NormalNoise(const Beams& beams, int k, const SurfaceShape& shape,
                              const Eigen::Vector3d& normal) const;
  bool AgreesWithVoxel(const PlaneTarget& plane) const;

  const VoxelMap& map_;
  CorrespondenceParams params_;
  double cos_max_voxel_angle_ = 1.0;
};

}  // namespace ealio::mapping
