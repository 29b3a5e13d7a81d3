#include "lio/scan_preparation.h"

#include <algorithm>
#include <optional>

namespace ealio::lio {
namespace {

constexpr double kNormalCloudVoxel = 0.2;  // m

}  // namespace

LidarScan ThinScan(const LidarScan& scan, int stride) {
  LidarScan out;
  out.time_begin = scan.time_begin;
  out.time_end = scan.time_end;
  const std::size_t k = static_cast<std::size_t>(std::max(1, stride));
  out.points.reserve(scan.points.size() / k + 1);
  for (std::size_t i = 0; i < scan.points.size(); i += k) out.points.push_back(scan.points[i]);
  return out;
}

ScanPreparation::ScanPreparation(const mapping::PreprocessParams& preprocess,
                                 const mapping::NormalParams& normals,
                                 const Eigen::Isometry3d& T_imu_lidar, ThreadPool* pool)
    : preprocess_(preprocess), normals_(normals), T_imu_lidar_(T_imu_lidar), pool_(pool) {}

PreparedScan ScanPreparation::Prepare(double time,
                                      const std::vector<Eigen::Vector3d>& points_lidar_end,
                                      bool with_normals) const {
  // Ranges, the blind zone and the normals' viewpoint are the LiDAR's, so this runs in its
  // frame; only the results move to the body frame.
  // The regions are fitted to the scan thinned to a fine grid: the same surfaces, a fraction
  // of the neighbours to visit (normals were most of the per-scan time at full resolution).
  // That grid is built while another thread downsamples the scan.
  std::vector<Eigen::Vector3d> normal_cloud;
  std::optional<mapping::PointGrid> normal_grid;
  mapping::FilteredPointsTask build_normal_grid;
  if (with_normals) {
    build_normal_grid = [&](const std::vector<Eigen::Vector3d>& filtered) {
      normal_cloud = mapping::VoxelCentroids(filtered, kNormalCloudVoxel);
      normal_grid.emplace(normal_cloud, normals_.max_radius());
    };
  }
  const mapping::PreprocessedScan pre =
      mapping::Preprocess(points_lidar_end, preprocess_, pool_, build_normal_grid);
  std::vector<mapping::MultiRadiusNormal> normals(pre.points.size());
  if (with_normals) {
    normals = normals_.ComputeStable(pre.points, *normal_grid, Eigen::Vector3d::Zero(), pool_);
  }
  const Eigen::Matrix3d R = T_imu_lidar_.linear();
  PreparedScan out;
  out.stats = pre.stats;
  BodyScan& b = out.body;
  b.time = time;
  b.sensor_origin = T_imu_lidar_.translation();
  const size_t n = pre.points.size();
  b.points.reserve(n);
  b.covariances.reserve(n);
  b.normals.reserve(n);
  // A LiDAR whose axes are the IMU's (the Avia and its built-in IMU) needs no rotation of
  // the covariances and normals, the same numbers at a fraction of the cost.
  const bool rotated = R != Eigen::Matrix3d::Identity();
  for (size_t i = 0; i < n; ++i) {
    b.points.push_back(T_imu_lidar_ * pre.points[i]);
    const Eigen::Matrix3d& C = pre.regularized_covariances[i];
    const Eigen::Vector3d& n_lidar = normals[i].normal;
    b.covariances.push_back(rotated ? Eigen::Matrix3d(R * C * R.transpose()) : C);
    b.normals.push_back(rotated ? Eigen::Vector3d(R * n_lidar) : n_lidar);
  }
  b.has_covariance = pre.has_covariance;
  out.map_points.reserve(pre.filtered.size());
  for (const Eigen::Vector3d& p : pre.filtered) out.map_points.push_back(T_imu_lidar_ * p);
  b.stable_normal.resize(n);
  for (size_t i = 0; i < n; ++i) {
    b.stable_normal[i] = normals[i].is_stable_plane ? 1 : 0;
    out.stable_normals += b.stable_normal[i];
  }
  return out;
}

}  // namespace ealio::lio
