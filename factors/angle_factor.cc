#include "factors/angle_factor.h"

#include <cmath>
#include <stdexcept>

#include "core/so3.h"

namespace ealio::factors {

AngleGeometry::AngleGeometry(const AngleObservation& obs, const Eigen::Matrix3d& R_world_imu_lin,
                             const AngleParams& params) {
  if (!obs.direction_body.allFinite() || !obs.normal_map.allFinite() ||
      !R_world_imu_lin.allFinite()) {
    throw std::invalid_argument("AngleGeometry: non-finite direction, normal or rotation");
  }
  if (!std::isfinite(params.weight) || params.weight < 0.0) {
    throw std::invalid_argument("AngleGeometry: weight must be finite and >= 0");
  }
  const double dq_norm = obs.direction_body.norm();
  if (!(dq_norm >= params.min_direction_norm) || dq_norm == 0.0) {
    throw std::invalid_argument("AngleGeometry: |dq| = " + std::to_string(dq_norm) +
                                " is below min_direction_norm");
  }
  const double d2_norm = obs.normal_map.norm();
  if (d2_norm < 1e-12) throw std::invalid_argument("AngleGeometry: zero map normal");
  dq_ = obs.direction_body;
  d2_ = obs.normal_map / d2_norm;
  // Normals are unsigned: pick the sign of d2 that the linearisation pose agrees with.
  if ((R_world_imu_lin * dq_).dot(d2_) < 0.0) d2_ = -d2_;
  inv_norm_ = 1.0 / dq_norm;
  weight_ = params.weight;
}

void AngleTerm::Evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& /*t*/, double* residual,
                         double* jacobian) const {
  const Eigen::Vector3d u = R * g_.direction_body() * g_.inverse_norm();  // eq. (4)
  const Eigen::Vector3d& d2 = g_.normal_map();
  residual[0] = g_.weight() * (1.0 - u.dot(d2));  // eq. (3)
  if (jacobian == nullptr) return;
  // Eq. (7): de/d(dtheta) = -d2^T (I - u u^T) (1/|d1|) (-R [dq]x), from eq. (5)
  // du/dd1 = (I - u u^T)/|d1| and eq. (6) d(R dq)/d(dtheta) = -R [dq]x. With a = (I - u u^T) d2,
  // the row is (w/|d1|) a^T R [dq]x = (w/|d1|) (R^T a x dq)^T.
  const Eigen::Vector3d a = d2 - u * u.dot(d2);
  const Eigen::Vector3d row =
      g_.weight() * g_.inverse_norm() * (R.transpose() * a).cross(g_.direction_body());
  Eigen::Map<Eigen::Matrix<double, 1, kPoseSize>> J(jacobian);
  J.segment<3>(kPos).setZero();
  J.segment<3>(kRot) = row.transpose();
  J(6) = 0.0;
}

void AngleCrossTerm::Evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& /*t*/,
                              double* residual, double* jacobian) const {
  const Eigen::Vector3d u = R * g_.direction_body() * g_.inverse_norm();
  const Eigen::Vector3d& d2 = g_.normal_map();
  Eigen::Map<Eigen::Vector3d> e(residual);
  e = g_.weight() * u.cross(d2);
  if (jacobian == nullptr) return;
  // e = -w [d2]x u, so de/d(dtheta) = -w [d2]x (I - u u^T)/|d1| (-R [dq]x), the same chain
  // rule as eq. (7) with -d2^T replaced by -[d2]x. (The projector is kept as the paper writes
  // it; it acts as the identity here, since u^T R [dq]x = dq^T [dq]x / |dq| = 0.)
  const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - u * u.transpose();
  Eigen::Map<Eigen::Matrix<double, 3, kPoseSize, Eigen::RowMajor>> J(jacobian);
  J.block<3, 3>(0, kPos).setZero();
  J.block<3, 3>(0, kRot) = g_.weight() * g_.inverse_norm() * so3::Hat(d2) * projector * R *
                           so3::Hat(g_.direction_body());
  J.col(6).setZero();
}

ceres::CostFunction* CreateAngleFactor(const AngleObservation& obs,
                                       const Eigen::Matrix3d& R_world_imu_lin,
                                       const AngleParams& params) {
  const AngleGeometry geometry(obs, R_world_imu_lin, params);
  if (params.type == AngleResidualType::kCross)
    return new AngleCrossFactor(AngleCrossTerm(geometry));
  return new AngleFactor(AngleTerm(geometry));
}

namespace {

template <class Term>
ceres::CostFunction* MakeBatch(const std::vector<AngleObservation>& obs, const Eigen::Matrix3d& R,
                               const AngleParams& params) {
  std::vector<Term> terms;
  terms.reserve(obs.size());
  for (const AngleObservation& o : obs) terms.emplace_back(AngleGeometry(o, R, params));
  return new BatchFactor<Term>(std::move(terms));
}

}  // namespace

ceres::CostFunction* CreateAngleBatchFactor(const std::vector<AngleObservation>& obs,
                                            const Eigen::Matrix3d& R_world_imu_lin,
                                            const AngleParams& params) {
  if (params.type == AngleResidualType::kCross) {
    return MakeBatch<AngleCrossTerm>(obs, R_world_imu_lin, params);
  }
  return MakeBatch<AngleTerm>(obs, R_world_imu_lin, params);
}

}  // namespace ealio::factors
