// One voxel of the map: a capped set of points with their running mean and scatter, the
// plane-like regularised covariance GICP matches against, the plane normal and planarity,
// the confidence q_v of the paper's Sec. III-C, the stamp of its last use and, per point, the
// stamp of the Insert call that added it.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "mapping/voxel_key.h"

namespace ealio::mapping {

struct Voxel {
  VoxelKey key;
  // The voxel's centre. Points are stored as single-precision offsets from it, which keeps
  // ~1e-8 m resolution at any distance from the world origin at half the memory of doubles.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  int num_points = 0;
  int max_points = 0;
  // Running mean and scatter sum_i (p_i - mean)(p_i - mean)^T of the stored points, updated
  // with Welford's algorithm (no cancellation, unlike sum p p^T - n mean mean^T).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  // Set once num_points >= VoxelMapParams::min_points_for_covariance; the fields below are
  // meaningful only then.
  bool has_covariance = false;
  Eigen::Matrix3d regularized_covariance = Eigen::Matrix3d::Identity();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, sign arbitrary
  double planarity = 0.0;                             // see SurfaceShape::planarity
  // q_v: stored as the caller's VoxelDecider says; 1 under the plain map update.
  double confidence = 1.0;
  // The VoxelMap::Insert call (1, 2, ...) that last changed this voxel.
  std::uint64_t last_used = 0;
  const Eigen::Vector3f* offsets = nullptr;  // num_points entries, owned by the map
  // num_points entries beside the offsets: the stamp of the Insert call that added each
  // point (VoxelMap::stamps()), so a map point can be traced to the scan that inserted it.
  const std::uint32_t* stamps = nullptr;

  bool full() const { return num_points >= max_points; }
  Eigen::Vector3d Point(int i) const { return center + offsets[i].cast<double>(); }
  // Sample covariance of the stored points (divides by n - 1); needs num_points >= 2.
  Eigen::Matrix3d Covariance() const { return scatter / (num_points - 1); }
};

}  // namespace ealio::mapping
