#include "lio/coarse_alignment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ealio::lio {

OdometryParams CoarseAlignment::Coarse(const OdometryParams& params, double scale) {
  if (!std::isfinite(scale) || !(scale > 1.0)) {
    throw std::invalid_argument("CoarseAlignment: scale must be finite and > 1");
  }
  OdometryParams p = params;
  p.map.voxel_size *= scale;
  p.map.plane_eigenvalues *= scale * scale;
  p.map.num_buckets = std::max(1, params.map.num_buckets / 16);  // far fewer voxels
  p.correspondence.plane_radius *= scale;
  p.correspondence.plane_max_residual *= scale;
  p.estimator.max_point_to_plane_distance *= scale;
  p.estimator.max_gicp_distance *= scale;
  p.estimator.reassociation_distance *= scale;
  // GICP and point-to-plane only: the coarse level moves the pose, the fine one refines it.
  p.estimator.mode = Mode::kBaseline;
  return p;
}

CoarseAlignment::CoarseAlignment(const OdometryParams& params, double scale, ThreadPool* pool)
    : params_(Coarse(params, scale)), map_(MapParams(params_)), estimator_(params_, pool) {}

void CoarseAlignment::Align(const BodyScan& scan, int max_rounds, factors::PosePriorFactor* prior,
                            Eigen::Isometry3d* T_world_body) const {
  estimator_.RegisterAt(scan, map_, max_rounds, T_world_body, prior);
}

}  // namespace ealio::lio
