#include "lio/pose_degeneracy.h"

namespace ealio::lio {

PoseDegeneracy::PoseDegeneracy(const OdometryParams& params)
    : params_(params),
      preparation_(params.preprocess, params.normals, params.T_imu_lidar),
      estimator_(params),
      map_(MapParams(params)) {}

PoseDegeneracyResult PoseDegeneracy::Add(double time,
                                         const std::vector<Eigen::Vector3d>& points_lidar,
                                         const Eigen::Isometry3d& T_world_lidar) {
  const PreparedScan prepared =
      preparation_.Prepare(time, points_lidar, params_.estimator.mode != Mode::kBaseline);
  // The scan's body is the IMU frame, as in the pipeline.
  const Eigen::Isometry3d T_world_body = T_world_lidar * params_.T_imu_lidar.inverse();
  PoseDegeneracyResult r;
  r.time = time;
  r.points_downsampled = static_cast<int>(prepared.body.points.size());
  const SolveReport terms = estimator_.LidarTermsAt(prepared.body, map_, T_world_body);
  if (terms.lidar_used) {
    r.assessed = true;
    r.assessment = degeneracy::AssessDegeneracy(
        terms.hessian.hessian, terms.hessian.mean_angle_residual, params_.degeneracy);
  }
  r.gicp = terms.gicp;
  r.point_to_plane = terms.point_to_plane;
  r.angle = terms.angle;
  std::vector<Eigen::Vector3d> points_world;
  points_world.reserve(prepared.body.points.size());
  for (const Eigen::Vector3d& p : prepared.body.points) points_world.push_back(T_world_body * p);
  map_.Insert(points_world, T_world_lidar.translation(), mapping::RangeTrade::kRefused);
  return r;
}

}  // namespace ealio::lio
