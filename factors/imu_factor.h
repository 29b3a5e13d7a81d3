// The IMU preintegration residual between two states i and j (the paper's r^prior, Forster et
// al. TRO 2017 eq. (45)), whitened by the square-root information of the preintegration
// covariance:  e = L r,  L^T L = Sigma^-1,  with r = Preintegration::Residual(i, j):
//   r = [R_i^T (p_j - p_i - v_i dt - g dt^2/2) - dp~,  Log(dR~^T R_i^T R_j),
//        R_i^T (v_j - v_i - g dt) - dv~,  b_a,j - b_a,i,  b_g,j - b_g,i],
// where ~ marks the first-order bias correction at state i's biases (core/preintegration.h).
#pragma once

#include <ceres/sized_cost_function.h>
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

class ImuFactor final
    : public ceres::SizedCostFunction<15, kPoseSize /* pose i */, kSpeedBiasSize /* speed-bias i */,
                                      kPoseSize /* pose j */, kSpeedBiasSize /* speed-bias j */> {
 public:
  // Keeps a copy of `preintegration`. Throws std::invalid_argument if its interval is not
  // positive or its covariance is not finite or is zero.
  explicit ImuFactor(const Preintegration& preintegration, const ImuFactorParams& params = {});

  static ImuFactor* Create(const Preintegration& preintegration,
                           const ImuFactorParams& params = {}) {
    return new ImuFactor(preintegration, params);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const Preintegration& preintegration() const { return preintegration_; }
  const Matrix15d& sqrt_information() const { return sqrt_info_; }

 private:
  Preintegration preintegration_;
  Matrix15d sqrt_info_;
};

}  // namespace ealio::factors
