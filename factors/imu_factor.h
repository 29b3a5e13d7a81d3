// The IMU preintegration residual between two states i and j (the paper's r^prior, Forster et
// al. TRO 2017 eq. (45)), whitened by the square-root information of the preintegration
// covariance:  e = L r,  L^T L = Sigma^-1,  with r = Preintegration::Residual(i, j):
//   r = [R_i^T (p_j - p_i - v_i dt - g dt^2/2) - dp~,  Log(dR~^T R_i^T R_j),
//        R_i^T (v_j - v_i - g dt) - dv~,  b_a,j - b_a,i,  b_g,j - b_g,i],
// where ~ marks the first-order bias correction at state i's biases (core/preintegration.h).
// g is GravityVector(noise().gravity), or, with a fifth parameter block theta (2 values, the
// world gravity's tilt), TiltedGravity(theta, noise().gravity).
#pragma once

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "core/pose.h"
#include "core/preintegration.h"

namespace ealio::factors {

struct ImuFactorParams {
  // Eigenvalues of the covariance are clamped from below to
  // max(min_eigenvalue, relative_min_eigenvalue * max eigenvalue) before inversion, which
  // guards a near-singular covariance (a very short interval, a zero noise density).
  double min_eigenvalue = 1e-20;
  double relative_min_eigenvalue = 1e-12;
};

constexpr int kGravityTiltSize = 2;

// Parameter blocks: pose i, speed-bias i, pose j, speed-bias j [, gravity tilt].
class ImuFactor final : public ceres::CostFunction {
 public:
  enum class Gravity { kFixed, kEstimated };

  // Keeps a copy of `preintegration`. Throws std::invalid_argument if its interval is not
  // positive or its covariance is not finite or is zero.
  explicit ImuFactor(const Preintegration& preintegration, const ImuFactorParams& params = {},
                     Gravity gravity = Gravity::kFixed);

  static ImuFactor* Create(const Preintegration& preintegration, const ImuFactorParams& params = {},
                           Gravity gravity = Gravity::kFixed) {
    return new ImuFactor(preintegration, params, gravity);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const Preintegration& preintegration() const { return preintegration_; }
  const Matrix15d& sqrt_information() const { return sqrt_info_; }
  bool estimates_gravity() const { return parameter_block_sizes().size() == 5; }

 private:
  Preintegration preintegration_;
  Matrix15d sqrt_info_;
};

}  // namespace ealio::factors
