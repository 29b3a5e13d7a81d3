#include "sim/imu_model.h"

#include <cmath>

#include "sim/constants.h"
#include "sim/sim_error.h"

namespace ealio::sim {

ImuModelParams XsensMti680g() { return ImuModelParams(); }

ImuModelParams Bmi088() {
  ImuModelParams p;
  p.name = "bmi088";
  p.rate = 200.0;
  p.gyro_noise = 3e-4;
  p.acc_noise = 2e-3;
  p.gyro_bias_walk = 5e-6;
  p.acc_bias_walk = 5e-5;
  p.gyro_bias_sigma = 5e-3;
  p.acc_bias_sigma = 8e-2;
  p.acc_scale = 1.0 / kGravity;
  return p;
}

ImuModelParams ImuPresetByName(const std::string& name) {
  if (name == "xsens_mti680g" || name == "xsens") return XsensMti680g();
  if (name == "bmi088") return Bmi088();
  throw SimError("unknown IMU model '" + name + "' (known: xsens_mti680g, bmi088)");
}

ImuSimulator::ImuSimulator(const ImuModelParams& params, const Eigen::Isometry3d& T_body_imu,
                           std::uint64_t seed)
    : params_(params), T_body_imu_(T_body_imu), rng_(seed) {
  if (!(params.rate > 0.0)) throw SimError("IMU " + params.name + ": rate must be positive");
  bias_acc_.setZero();
  bias_gyro_.setZero();
  if (params.noise) {
    for (int i = 0; i < 3; ++i) bias_acc_[i] = rng_.Normal(0.0, params.acc_bias_sigma);
    for (int i = 0; i < 3; ++i) bias_gyro_[i] = rng_.Normal(0.0, params.gyro_bias_sigma);
  }
  initial_bias_acc_ = bias_acc_;
  initial_bias_gyro_ = bias_gyro_;
}

ImuSample ImuSimulator::Exact(const Kinematics& k) const {
  const Eigen::Vector3d& r = T_body_imu_.translation();
  const Eigen::Matrix3d R_wb = k.q_world_body.toRotationMatrix();
  const Eigen::Matrix3d R_bi = T_body_imu_.linear();
  const Eigen::Vector3d& w = k.omega_body;
  const Eigen::Vector3d a_imu = k.a_world + R_wb * (k.alpha_body.cross(r) + w.cross(w.cross(r)));
  const Eigen::Vector3d g(0.0, 0.0, -kGravity);
  ImuSample s;
  s.time = k.time;
  s.acc = R_bi.transpose() * (R_wb.transpose() * (a_imu - g));
  s.gyro = R_bi.transpose() * w;
  return s;
}

ImuSample ImuSimulator::Measure(const Kinematics& k) {
  ImuSample s = Exact(k);
  if (!params_.noise) return s;
  const double dt = 1.0 / params_.rate;
  const double sa = params_.acc_noise / std::sqrt(dt), sg = params_.gyro_noise / std::sqrt(dt);
  for (int i = 0; i < 3; ++i) s.acc[i] += bias_acc_[i] + sa * rng_.Normal();
  for (int i = 0; i < 3; ++i) s.gyro[i] += bias_gyro_[i] + sg * rng_.Normal();
  const double wa = params_.acc_bias_walk * std::sqrt(dt);
  const double wg = params_.gyro_bias_walk * std::sqrt(dt);
  for (int i = 0; i < 3; ++i) bias_acc_[i] += wa * rng_.Normal();
  for (int i = 0; i < 3; ++i) bias_gyro_[i] += wg * rng_.Normal();
  return s;
}

}  // namespace ealio::sim
