// Holds the accelerometer bias along given body directions at a given value:
//   e_i = d_i . (b_a - b_held) / sigma,  i = 1..3,  on the speed-bias block [v, b_a, b_g].
// Along a direction the LiDAR does not observe (a tunnel's axis), nothing tells a change of
// the bias from a change of the velocity; left free, the bias absorbs whatever motion the
// LiDAR's weak residuals pull towards. Added to every scan while the direction stays weak,
// the holds accumulate through the marginalisation: the longer the stretch, the firmer the
// bias stays at what it was before the stretch began.
#pragma once

#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "core/pose.h"

namespace ealio::factors {

class BiasHoldFactor final : public ceres::CostFunction {
 public:
  // Throws std::invalid_argument unless 1 to 3 finite directions (normalised here) are given,
  // held is finite and sigma (m/s^2) is finite and positive.
  BiasHoldFactor(const std::vector<Eigen::Vector3d>& directions_body, const Eigen::Vector3d& held,
                 double sigma);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::vector<Eigen::Vector3d> directions_;
  Eigen::Vector3d held_;
  double inv_sigma_;
};

}  // namespace ealio::factors
