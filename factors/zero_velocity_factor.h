// The zero-velocity update: while the platform is still, its velocity is zero.
//   e = v / sigma  on the speed-bias block [v, b_a, b_g] of one state.
// A stop is the one measurement along a tunnel's axis a real robot gets; held over a stop it
// also makes the accelerometer bias (with the tilt the LiDAR holds) observable from the IMU.
#pragma once

#include <ceres/sized_cost_function.h>

#include "core/pose.h"

namespace ealio::factors {

class ZeroVelocityFactor final
    : public ceres::SizedCostFunction<3, kSpeedBiasSize /* speed-bias */> {
 public:
  // Throws std::invalid_argument unless sigma (m/s) is finite and positive.
  explicit ZeroVelocityFactor(double sigma);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double inv_sigma_;
};

}  // namespace ealio::factors
