// IMU preintegration on the manifold (Forster et al., "On-Manifold Preintegration", TRO 2017),
// with the bias Jacobians for first-order bias correction and the 15x15 covariance.
//
// Error-state order, used by the covariance, the bias Jacobians and the IMU residual alike:
//   [dp(0..2), dtheta(3..5), dv(6..8), db_a(9..11), db_g(12..14)].
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/types.h"

namespace ealio {

// Continuous-time noise densities of an IMU.
struct ImuNoiseParams {
  double acc_noise = 5.3e-4;     // m/s^2/sqrt(Hz)
  double gyro_noise = 1.2e-4;    // rad/s/sqrt(Hz)
  double acc_bias_walk = 3e-5;   // m/s^3/sqrt(Hz)
  double gyro_bias_walk = 4e-6;  // rad/s^2/sqrt(Hz)
  double gravity = 9.80665;      // m/s^2, magnitude
};

// The world frame is gravity-aligned with z up: gravity = (0, 0, -g).
inline Eigen::Vector3d GravityVector(double g) { return Eigen::Vector3d(0.0, 0.0, -g); }

// Gravity tilted from (0, 0, -g) by a rotation about the world's x and y axes:
// g(theta) = Exp([theta_x, theta_y, 0]) (0, 0, -g). A still start cannot tell a horizontal
// accelerometer bias from a tilt of the world, so the world it fixes is off the true vertical
// by about |b_a,xy| / g; estimating theta lets the first turns take the difference back.
Eigen::Vector3d TiltedGravity(const Eigen::Vector2d& theta, double g);
// d g(theta) / d theta (3 x 2).
Eigen::Matrix<double, 3, 2> TiltedGravityJacobian(const Eigen::Vector2d& theta, double g);

// The accelerometer noise density lowered along a few directions: `scale` times acc_noise along
// each of `directions` (orthonormal, in the body frame at the interval's start; they turn with
// the body over the interval), acc_noise across them. The IMU factor then resists motion along
// them more: where the LiDAR cannot measure a direction, its weak pull must not outweigh the
// accelerometer (lio/odometry_params.h ImuTrustParams).
struct AccNoiseShape {
  std::vector<Eigen::Vector3d> directions;
  double scale = 1.0;
  bool active() const { return !directions.empty() && scale != 1.0; }
};

constexpr int kPreP = 0;
constexpr int kPreR = 3;
constexpr int kPreV = 6;
constexpr int kPreBa = 9;
constexpr int kPreBg = 12;

using Matrix15d = Eigen::Matrix<double, 15, 15>;
using Vector15d = Eigen::Matrix<double, 15, 1>;

class Preintegration {
 public:
  Preintegration(const Eigen::Vector3d& bias_acc, const Eigen::Vector3d& bias_gyro,
                 const ImuNoiseParams& noise, const AccNoiseShape& shape = {});

  // Integrates a measurement held constant over dt seconds. The step is integrated exactly
  // for constant (acc, gyro), so constant-rate motion is reproduced to rounding error.
  void IntegrateMeasurement(double dt, const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro);

  // Integrates the samples between t0 and t1: each interval between consecutive samples uses
  // the midpoint of its two samples; the ends are interpolated linearly. Samples must be
  // sorted by time and cover [t0, t1] (the first at or before t0, the last at or after t1).
  // `after_step`, if given, is called with the time reached after every step.
  void IntegrateSamples(const std::vector<ImuSample>& samples, double t0, double t1,
                        const std::function<void(double)>& after_step = nullptr);

  // Re-integrates every stored measurement with new linearisation biases.
  void Repropagate(const Eigen::Vector3d& bias_acc, const Eigen::Vector3d& bias_gyro);

  double delta_t() const { return delta_t_; }
  const Eigen::Quaterniond& delta_q() const { return delta_q_; }
  const Eigen::Vector3d& delta_v() const { return delta_v_; }
  const Eigen::Vector3d& delta_p() const { return delta_p_; }
  const Eigen::Vector3d& bias_acc() const { return bias_acc_; }
  const Eigen::Vector3d& bias_gyro() const { return bias_gyro_; }
  const Matrix15d& covariance() const { return covariance_; }
  const ImuNoiseParams& noise() const { return noise_; }
  const AccNoiseShape& acc_noise_shape() const { return shape_; }

  // Jacobians of the preintegrated terms w.r.t. the biases (at the linearisation biases);
  // dR_dbg is w.r.t. the right perturbation of delta_q.
  const Eigen::Matrix3d& dp_dba() const { return dp_dba_; }
  const Eigen::Matrix3d& dp_dbg() const { return dp_dbg_; }
  const Eigen::Matrix3d& dR_dbg() const { return dR_dbg_; }
  const Eigen::Matrix3d& dv_dba() const { return dv_dba_; }
  const Eigen::Matrix3d& dv_dbg() const { return dv_dbg_; }

  // The preintegrated terms corrected to first order for biases (ba, bg).
  Eigen::Quaterniond CorrectedDeltaQ(const Eigen::Vector3d& bg) const;
  Eigen::Vector3d CorrectedDeltaV(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) const;
  Eigen::Vector3d CorrectedDeltaP(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) const;

  // The state at the end of the interval predicted from `start` (biases kept), under
  // GravityVector(noise().gravity) or the given world gravity.
  NavState Predict(const NavState& start) const;
  NavState Predict(const NavState& start, const Eigen::Vector3d& gravity) const;

  // The 15-d residual between two states (Forster eq. 45, with first-order bias correction):
  // r = [R_i^T(p_j - p_i - v_i dt - g dt^2/2) - dp, Log(dR^T R_i^T R_j),
  //      R_i^T(v_j - v_i - g dt) - dv, b_a,j - b_a,i, b_g,j - b_g,i].
  Vector15d Residual(const NavState& i, const NavState& j) const;

 private:
  struct Measurement {
    double dt;
    Eigen::Vector3d acc;
    Eigen::Vector3d gyro;
  };
  void Reset();
  void Propagate(const Measurement& m);

  // The step's discrete noise variances (order n_a, n_g, n_ba, n_bg), and their covariance
  // with the accelerometer's shaped (shape_ active) for the body at R.
  Eigen::Matrix<double, 12, 1> StepVariances(double h) const;
  Eigen::Matrix<double, 12, 12> ShapedNoise(const Eigen::Matrix<double, 12, 1>& q,
                                            const Eigen::Matrix3d& R) const;

  ImuNoiseParams noise_;
  AccNoiseShape shape_;
  Eigen::Vector3d bias_acc_;
  Eigen::Vector3d bias_gyro_;
  std::vector<Measurement> measurements_;

  double delta_t_ = 0.0;
  Eigen::Quaterniond delta_q_;
  Eigen::Vector3d delta_v_;
  Eigen::Vector3d delta_p_;
  Matrix15d covariance_;
  Eigen::Matrix3d dp_dba_, dp_dbg_, dR_dbg_, dv_dba_, dv_dbg_;
};

}  // namespace ealio
