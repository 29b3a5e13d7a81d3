#include "factors/point_to_plane_factor.h"

#include <cmath>
#include <stdexcept>

namespace ealio::factors {

PointToPlaneTerm PointToPlaneTerm::Create(const Eigen::Vector3d& p_body,
                                          const Eigen::Vector3d& normal_map,
                                          const Eigen::Vector3d& point_on_plane, double weight) {
  if (!p_body.allFinite() || !normal_map.allFinite() || !point_on_plane.allFinite()) {
    throw std::invalid_argument("PointToPlaneTerm: non-finite point, normal or plane point");
  }
  if (!std::isfinite(weight) || weight < 0.0) {
    throw std::invalid_argument("PointToPlaneTerm: weight must be finite and >= 0");
  }
  const double norm = normal_map.norm();
  if (norm < 1e-12) throw std::invalid_argument("PointToPlaneTerm: zero plane normal");
  PointToPlaneTerm term;
  term.p_body_ = p_body;
  term.weighted_normal_ = weight / norm * normal_map;
  term.weighted_offset_ = term.weighted_normal_.dot(point_on_plane);
  return term;
}

void PointToPlaneTerm::Evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                double* residual, double* jacobian) const {
  const Eigen::Vector3d Rp = R * p_body_;
  residual[0] = weighted_normal_.dot(Rp + t) - weighted_offset_;
  if (jacobian == nullptr) return;
  // dr/d(dp) = w n^T;  dr/d(dtheta) = -w n^T R [p]x = w (p x R^T n)^T.
  Eigen::Map<Eigen::Matrix<double, 1, kPoseSize>> J(jacobian);
  J.segment<3>(kPos) = weighted_normal_.transpose();
  J.segment<3>(kRot) = p_body_.cross(R.transpose() * weighted_normal_).transpose();
  J(6) = 0.0;
}

}  // namespace ealio::factors
