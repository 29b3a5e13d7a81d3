#include "lio/constant_velocity.h"

#include "core/so3.h"

namespace ealio::lio {

void ConstantVelocityModel::Reset() { *this = ConstantVelocityModel(); }

void ConstantVelocityModel::Add(double time, const Eigen::Isometry3d& T_world_body) {
  if (time_ && time > *time_) {
    const double dt = time - *time_;
    const Eigen::Isometry3d delta = pose_.inverse() * T_world_body;
    w_body_ = so3::Log(delta.linear()) / dt;
    v_body_ = delta.translation() / dt;
    has_velocity_ = true;
  }
  time_ = time;
  pose_ = T_world_body;
}

Eigen::Isometry3d ConstantVelocityModel::Motion(double dt) const {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  M.linear() = so3::Exp(w_body_ * dt);
  M.translation() = v_body_ * dt;
  return M;
}

Eigen::Isometry3d ConstantVelocityModel::Predict(double time) const {
  return started() ? pose_ * Motion(time - *time_) : pose_;
}

}  // namespace ealio::lio
