// IMU measurement model: exact specific force and angular rate of the IMU frame from the
// body trajectory, plus the discrete noise of a real sensor,
//   f_meas = R_wi^T (a_i - g) + b_a + n_a,  w_meas = w_i + b_g + n_g,
//   n ~ N(0, sigma^2 / dt) (white noise of density sigma sampled every dt),
//   b_{k+1} = b_k + sigma_b sqrt(dt) N(0, 1) (random walk of density sigma_b).
// An IMU mounted at T_body_imu sees the lever-arm acceleration of its own origin:
//   a_i = a_b + R_wb (alpha x r + w x (w x r)),  r = t_body_imu.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/types.h"
#include "sim/random.h"
#include "sim/trajectory.h"

namespace ealio::sim {

struct ImuModelParams {
  std::string name = "xsens_mti680g";
  double rate = 400.0;            // Hz
  double gyro_noise = 1.2e-4;     // rad/s/sqrt(Hz)
  double acc_noise = 5.3e-4;      // m/s^2/sqrt(Hz)
  double gyro_bias_walk = 4e-6;   // rad/s^2/sqrt(Hz)
  double acc_bias_walk = 3e-5;    // m/s^3/sqrt(Hz)
  double gyro_bias_sigma = 2e-3;  // rad/s, spread of the initial bias (drawn from the seed)
  double acc_bias_sigma = 3e-2;   // m/s^2, spread of the initial bias
  double acc_scale = 1.0;         // factor applied when written (1/9.80665: written in g)
  bool noise = true;              // false: exact measurements, zero biases
};

// Xsens MTi-680G (BotanicGarden's /imu/data), 400 Hz, m/s^2.
ImuModelParams XsensMti680g();
// Bosch BMI088 inside the Livox Avia (BotanicGarden's /livox/imu), 200 Hz, written in g.
ImuModelParams Bmi088();
// By name ("xsens_mti680g", "bmi088"); throws SimError for another name.
ImuModelParams ImuPresetByName(const std::string& name);

class ImuSimulator {
 public:
  ImuSimulator(const ImuModelParams& params, const Eigen::Isometry3d& T_body_imu,
               std::uint64_t seed);

  // The noise-free measurement of the IMU at the body state k.
  ImuSample Exact(const Kinematics& k) const;
  // The next noisy measurement: call with increasing times, one per sample period.
  ImuSample Measure(const Kinematics& k);

  const Eigen::Vector3d& bias_acc() const { return bias_acc_; }
  const Eigen::Vector3d& bias_gyro() const { return bias_gyro_; }
  const Eigen::Vector3d& initial_bias_acc() const { return initial_bias_acc_; }
  const Eigen::Vector3d& initial_bias_gyro() const { return initial_bias_gyro_; }
  const ImuModelParams& params() const { return params_; }

 private:
  ImuModelParams params_;
  Eigen::Isometry3d T_body_imu_;
  Rng rng_;
  Eigen::Vector3d bias_acc_, bias_gyro_, initial_bias_acc_, initial_bias_gyro_;
};

}  // namespace ealio::sim
