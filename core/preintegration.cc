#include "core/preintegration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/so3.h"

namespace ealio {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Closed-form integrals of a constant-rate rotation over one step of length h with
// phi = w h, W = [phi]x, theta = |phi|:
//   A = int_0^h Exp(w t) dt               = h   (I + c1 W + c2 W^2)   (h times Jl(phi))
//   B = int_0^h int_0^t Exp(w s) ds dt    = h^2 (I/2 + c2 W + c3 W^2)
// with c1 = (1 - cos)/theta^2, c2 = (theta - sin)/theta^3, c3 = (theta^2/2 + cos - 1)/theta^4.
struct StepIntegrals {
  Matrix3d A;
  Matrix3d B;
};

StepIntegrals IntegrateRotation(const Vector3d& phi, double h) {
  const double t = phi.norm();
  const double t2 = t * t;
  double c1, c2, c3;
  if (t < 1e-3) {  // Taylor series: the closed forms cancel catastrophically near zero
    c1 = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    c2 = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
    c3 = 1.0 / 24.0 - t2 / 720.0 + t2 * t2 / 40320.0;
  } else {
    c1 = (1.0 - std::cos(t)) / t2;
    c2 = (t - std::sin(t)) / (t2 * t);
    c3 = (0.5 * t2 + std::cos(t) - 1.0) / (t2 * t2);
  }
  const Matrix3d W = so3::Hat(phi);
  const Matrix3d W2 = W * W;
  return {h * (Matrix3d::Identity() + c1 * W + c2 * W2),
          h * h * (0.5 * Matrix3d::Identity() + c2 * W + c3 * W2)};
}

}  // namespace

Preintegration::Preintegration(const Vector3d& bias_acc, const Vector3d& bias_gyro,
                               const ImuNoiseParams& noise, const AccNoiseShape& shape)
    : noise_(noise), shape_(shape), bias_acc_(bias_acc), bias_gyro_(bias_gyro) {
  Reset();
}

void Preintegration::Reset() {
  delta_t_ = 0.0;
  delta_q_.setIdentity();
  delta_v_.setZero();
  delta_p_.setZero();
  covariance_.setZero();
  dp_dba_.setZero();
  dp_dbg_.setZero();
  dR_dbg_.setZero();
  dv_dba_.setZero();
  dv_dbg_.setZero();
}

void Preintegration::IntegrateMeasurement(double dt, const Vector3d& acc, const Vector3d& gyro) {
  if (!(dt >= 0.0) || !acc.allFinite() || !gyro.allFinite()) {
    throw std::invalid_argument("Preintegration: non-finite measurement or negative dt");
  }
  if (dt == 0.0) return;
  measurements_.push_back({dt, acc, gyro});
  Propagate(measurements_.back());
}

void Preintegration::IntegrateSamples(const std::vector<ImuSample>& samples, double t0, double t1,
                                      const std::function<void(double)>& after_step) {
  if (samples.size() < 2 || samples.front().time > t0 || samples.back().time < t1 || t1 < t0) {
    throw std::invalid_argument("Preintegration: samples do not cover the interval");
  }
  auto interpolate = [](const ImuSample& a, const ImuSample& b, double t) {
    const double s = b.time > a.time ? (t - a.time) / (b.time - a.time) : 0.0;
    return ImuSample{t, a.acc + s * (b.acc - a.acc), a.gyro + s * (b.gyro - a.gyro)};
  };
  for (size_t k = 0; k + 1 < samples.size(); ++k) {
    const double a = std::max(samples[k].time, t0);
    const double b = std::min(samples[k + 1].time, t1);
    if (b <= a) continue;
    const ImuSample s0 = interpolate(samples[k], samples[k + 1], a);
    const ImuSample s1 = interpolate(samples[k], samples[k + 1], b);
    IntegrateMeasurement(b - a, 0.5 * (s0.acc + s1.acc), 0.5 * (s0.gyro + s1.gyro));
    if (after_step) after_step(b);
  }
}

void Preintegration::Repropagate(const Vector3d& bias_acc, const Vector3d& bias_gyro) {
  bias_acc_ = bias_acc;
  bias_gyro_ = bias_gyro;
  Reset();
  for (const Measurement& m : measurements_) Propagate(m);
}

Eigen::Matrix<double, 12, 1> Preintegration::StepVariances(double h) const {
  // Discrete noise: white noise of density s has variance s^2/h over a step held constant;
  // a random walk of density s adds s^2 h.
  Eigen::Matrix<double, 12, 1> q;
  q << Vector3d::Constant(noise_.acc_noise * noise_.acc_noise / h),
      Vector3d::Constant(noise_.gyro_noise * noise_.gyro_noise / h),
      Vector3d::Constant(noise_.acc_bias_walk * noise_.acc_bias_walk * h),
      Vector3d::Constant(noise_.gyro_bias_walk * noise_.gyro_bias_walk * h);
  return q;
}

Eigen::Matrix<double, 12, 12> Preintegration::ShapedNoise(const Eigen::Matrix<double, 12, 1>& q,
                                                          const Matrix3d& R) const {
  Eigen::Matrix<double, 12, 12> Q = q.asDiagonal();
  // The directions in this step's body frame: R rotates it into the interval's start frame.
  const double shrink = 1.0 - shape_.scale * shape_.scale;
  for (const Vector3d& d_start : shape_.directions) {
    const Vector3d d = R.transpose() * d_start;
    Q.topLeftCorner<3, 3>() -= shrink * q(0) * d * d.transpose();
  }
  return Q;
}

void Preintegration::Propagate(const Measurement& m) {
  const double h = m.dt;
  const Vector3d a = m.acc - bias_acc_;
  const Vector3d w = m.gyro - bias_gyro_;
  const Vector3d phi = w * h;
  const StepIntegrals I = IntegrateRotation(phi, h);
  const Matrix3d R = delta_q_.toRotationMatrix();
  const Matrix3d E = so3::Exp(phi);
  const Matrix3d Jr = so3::RightJacobian(phi);
  const Vector3d Aa = I.A * a;
  const Vector3d Ba = I.B * a;
  // d(A a)/d(b_g) and d(B a)/d(b_g) to leading order: A a ~ h a + h^2/2 w x a, B a ~ h^2/2 a +
  // h^3/6 w x a, and b_g enters as -w.
  const Matrix3d dAa_dbg = 0.5 * h * h * so3::Hat(a);
  const Matrix3d dBa_dbg = h * h * h / 6.0 * so3::Hat(a);

  // Error-state transition F and noise input G (noise order: n_a, n_g, n_ba, n_bg).
  Matrix15d F = Matrix15d::Identity();
  F.block<3, 3>(kPreP, kPreR) = -R * so3::Hat(Ba);
  F.block<3, 3>(kPreP, kPreV) = h * Matrix3d::Identity();
  F.block<3, 3>(kPreP, kPreBa) = -R * I.B;
  F.block<3, 3>(kPreP, kPreBg) = R * dBa_dbg;
  F.block<3, 3>(kPreR, kPreR) = E.transpose();
  F.block<3, 3>(kPreR, kPreBg) = -Jr * h;
  F.block<3, 3>(kPreV, kPreR) = -R * so3::Hat(Aa);
  F.block<3, 3>(kPreV, kPreBa) = -R * I.A;
  F.block<3, 3>(kPreV, kPreBg) = R * dAa_dbg;
  Eigen::Matrix<double, 15, 12> G = Eigen::Matrix<double, 15, 12>::Zero();
  G.block<3, 3>(kPreP, 0) = -R * I.B;
  G.block<3, 3>(kPreP, 3) = R * dBa_dbg;
  G.block<3, 3>(kPreR, 3) = -Jr * h;
  G.block<3, 3>(kPreV, 0) = -R * I.A;
  G.block<3, 3>(kPreV, 3) = R * dAa_dbg;
  G.block<3, 3>(kPreBa, 6).setIdentity();
  G.block<3, 3>(kPreBg, 9).setIdentity();
  const Eigen::Matrix<double, 12, 1> q = StepVariances(h);
  if (shape_.active()) {
    covariance_ = F * covariance_ * F.transpose() + G * ShapedNoise(q, R) * G.transpose();
  } else {
    covariance_ = F * covariance_ * F.transpose() + G * q.asDiagonal() * G.transpose();
  }

  // Bias Jacobians (the same linearisation as F, so they agree with the covariance).
  dp_dba_ += h * dv_dba_ - R * I.B;
  dp_dbg_ += h * dv_dbg_ - R * so3::Hat(Ba) * dR_dbg_ + R * dBa_dbg;
  dv_dba_ -= R * I.A;
  dv_dbg_ += -R * so3::Hat(Aa) * dR_dbg_ + R * dAa_dbg;
  dR_dbg_ = E.transpose() * dR_dbg_ - Jr * h;

  // The deltas themselves, exact for a constant measurement over the step.
  delta_p_ += h * delta_v_ + R * Ba;
  delta_v_ += R * Aa;
  delta_q_ = (delta_q_ * so3::ExpQuat(phi)).normalized();
  delta_t_ += h;
}

Eigen::Quaterniond Preintegration::CorrectedDeltaQ(const Vector3d& bg) const {
  return (delta_q_ * so3::ExpQuat(dR_dbg_ * (bg - bias_gyro_))).normalized();
}

Vector3d Preintegration::CorrectedDeltaV(const Vector3d& ba, const Vector3d& bg) const {
  return delta_v_ + dv_dba_ * (ba - bias_acc_) + dv_dbg_ * (bg - bias_gyro_);
}

Vector3d Preintegration::CorrectedDeltaP(const Vector3d& ba, const Vector3d& bg) const {
  return delta_p_ + dp_dba_ * (ba - bias_acc_) + dp_dbg_ * (bg - bias_gyro_);
}

Vector3d TiltedGravity(const Eigen::Vector2d& theta, double g) {
  return so3::Exp(Vector3d(theta.x(), theta.y(), 0.0)) * GravityVector(g);
}

Eigen::Matrix<double, 3, 2> TiltedGravityJacobian(const Eigen::Vector2d& theta, double g) {
  // Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d) and Exp(w) g0 ~= g0 - [g0]x w.
  const Vector3d phi(theta.x(), theta.y(), 0.0);
  const Eigen::Matrix3d J = -so3::Exp(phi) * so3::Hat(GravityVector(g)) * so3::RightJacobian(phi);
  return J.leftCols<2>();
}

NavState Preintegration::Predict(const NavState& s) const {
  return Predict(s, GravityVector(noise_.gravity));
}

NavState Preintegration::Predict(const NavState& s, const Vector3d& g) const {
  const double dt = delta_t_;
  NavState out = s;
  out.time = s.time + dt;
  out.q_world_imu = (s.q_world_imu * CorrectedDeltaQ(s.bias_gyro)).normalized();
  out.v_world = s.v_world + g * dt + s.q_world_imu * CorrectedDeltaV(s.bias_acc, s.bias_gyro);
  out.p_world_imu = s.p_world_imu + s.v_world * dt + 0.5 * g * dt * dt +
                    s.q_world_imu * CorrectedDeltaP(s.bias_acc, s.bias_gyro);
  return out;
}

Vector15d Preintegration::Residual(const NavState& i, const NavState& j) const {
  const Vector3d g = GravityVector(noise_.gravity);
  const double dt = delta_t_;
  const Eigen::Quaterniond qi_inv = i.q_world_imu.conjugate();
  Vector15d r;
  r.segment<3>(kPreP) =
      qi_inv * (j.p_world_imu - i.p_world_imu - i.v_world * dt - 0.5 * g * dt * dt) -
      CorrectedDeltaP(i.bias_acc, i.bias_gyro);
  r.segment<3>(kPreR) =
      so3::LogQuat(CorrectedDeltaQ(i.bias_gyro).conjugate() * qi_inv * j.q_world_imu);
  r.segment<3>(kPreV) =
      qi_inv * (j.v_world - i.v_world - g * dt) - CorrectedDeltaV(i.bias_acc, i.bias_gyro);
  r.segment<3>(kPreBa) = j.bias_acc - i.bias_acc;
  r.segment<3>(kPreBg) = j.bias_gyro - i.bias_gyro;
  return r;
}

}  // namespace ealio
