#include "lio/scan_preparation.h"

namespace ealio::lio {

ScanPreparation::ScanPreparation(const mapping::PreprocessParams& preprocess,
                                 const mapping::NormalParams& normals,
                                 const Eigen::Isometry3d& T_imu_lidar)
    : preprocess_(preprocess), normals_(normals), T_imu_lidar_(T_imu_lidar) {}

PreparedScan ScanPreparation::Prepare(double time,
                                      const std::vector<Eigen::Vector3d>& points_lidar_end) const {
  // Ranges, the blind zone and the normals' viewpoint are the LiDAR's, so this runs in its
  // frame; only the results move to the body frame.
  const mapping::PreprocessedScan pre = mapping::Preprocess(points_lidar_end, preprocess_);
  const std::vector<mapping::MultiRadiusNormal> normals =
      normals_.Compute(pre.points, pre.filtered, Eigen::Vector3d::Zero());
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
  for (size_t i = 0; i < n; ++i) {
    b.points.push_back(T_imu_lidar_ * pre.points[i]);
    b.covariances.push_back(R * pre.regularized_covariances[i] * R.transpose());
    b.normals.push_back(R * normals[i].normal);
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
