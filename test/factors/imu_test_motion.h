// A smooth known motion with its exact IMU measurements, and state <-> parameter blocks.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/pose.h"
#include "core/preintegration.h"
#include "core/so3.h"
#include "core/types.h"

namespace ealio::factors::testing {

using Eigen::Vector3d;

// A smooth known motion: p(t) and R(t) = Exp(phi(t)) in closed form, and its exact IMU.
struct Motion {
  Vector3d p(double t) const {
    return {2.0 * std::sin(0.5 * t), 1.5 * std::cos(0.3 * t), 0.3 * std::sin(t)};
  }
  Vector3d v(double t) const {
    return {std::cos(0.5 * t), -0.45 * std::sin(0.3 * t), 0.3 * std::cos(t)};
  }
  Vector3d a(double t) const {
    return {-0.5 * std::sin(0.5 * t), -0.135 * std::cos(0.3 * t), -0.3 * std::sin(t)};
  }
  Vector3d phi(double t) const { return {0.1 * std::sin(t), 0.2 * std::cos(0.7 * t), 0.5 * t}; }
  Vector3d phi_dot(double t) const { return {0.1 * std::cos(t), -0.14 * std::sin(0.7 * t), 0.5}; }
  // R(t + dt) = Exp(phi + phi_dot dt) ~= R(t) Exp(Jr(phi) phi_dot dt): body rate = Jr phi_dot.
  ImuSample Imu(double t, double g, const Vector3d& ba, const Vector3d& bg) const {
    const Eigen::Matrix3d R = so3::Exp(phi(t));
    return {t, R.transpose() * (a(t) - GravityVector(g)) + ba,
            so3::RightJacobian(phi(t)) * phi_dot(t) + bg};
  }
  NavState State(double t, const Vector3d& ba, const Vector3d& bg) const {
    NavState s;
    s.time = t;
    s.q_world_imu = so3::ExpQuat(phi(t));
    s.p_world_imu = p(t);
    s.v_world = v(t);
    s.bias_acc = ba;
    s.bias_gyro = bg;
    return s;
  }
};

inline std::vector<double> PoseBlock(const NavState& s) {
  std::vector<double> b(kPoseSize);
  SetPose(s.p_world_imu, s.q_world_imu, b.data());
  return b;
}

inline std::vector<double> SpeedBiasBlock(const NavState& s) {
  std::vector<double> b(kSpeedBiasSize);
  Eigen::Map<Vector3d>(b.data()) = s.v_world;
  Eigen::Map<Vector3d>(b.data() + 3) = s.bias_acc;
  Eigen::Map<Vector3d>(b.data() + 6) = s.bias_gyro;
  return b;
}

}  // namespace ealio::factors::testing
