// The point-to-plane residual of one scan point against a plane of the map (the paper's
// e^p2p):  r = w * n^T (R p + t - q),  n the unit plane normal, q a point on the plane, w an
// optional weight (for example from the plane's fit quality).
#pragma once

#include <Eigen/Core>

#include "factors/point_factor.h"

namespace ealio::factors {

class PointToPlaneTerm {
 public:
  static constexpr int kResiduals = 1;

  // p_body: the scan point in the IMU/body frame; normal_map (normalised here) and
  // point_on_plane: the plane in the world frame. Throws std::invalid_argument on non-finite
  // input, a zero normal or a negative weight.
  static PointToPlaneTerm Create(const Eigen::Vector3d& p_body, const Eigen::Vector3d& normal_map,
                                 const Eigen::Vector3d& point_on_plane, double weight = 1.0);

  void Evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double* residual,
                double* jacobian) const;

 private:
  Eigen::Vector3d p_body_;
  Eigen::Vector3d weighted_normal_;  // w n
  double weighted_offset_ = 0.0;     // w n^T q
};

using PointToPlaneFactor = PointFactor<PointToPlaneTerm>;
using PointToPlaneBatchFactor = BatchFactor<PointToPlaneTerm>;

}  // namespace ealio::factors
