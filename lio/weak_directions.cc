#include "lio/weak_directions.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace ealio::lio {

void Validate(const WeakDirectionParams& params) {
  if (!std::isfinite(params.max_condition) || !(params.max_condition > 1.0)) {
    throw std::invalid_argument("weak_directions.max_condition must be finite and > 1");
  }
  if (!std::isfinite(params.release_condition) || !(params.release_condition > 1.0) ||
      params.release_condition > params.max_condition) {
    throw std::invalid_argument(
        "weak_directions.release_condition must be in (1, weak_directions.max_condition]");
  }
}

std::vector<Eigen::Vector3d> WeakTranslationDirections(const Eigen::Matrix3d& H_tt,
                                                       const WeakDirectionParams& params) {
  std::vector<Eigen::Vector3d> weak;
  if (!H_tt.allFinite()) return weak;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (H_tt + H_tt.transpose()));
  const Eigen::Vector3d& lambda = eig.eigenvalues();  // ascending
  if (!(lambda(2) > 0.0)) return weak;
  for (int i = 0; i < 3; ++i) {
    if (lambda(i) * params.max_condition >= lambda(2)) break;
    Eigen::Vector3d d = eig.eigenvectors().col(i);
    int largest = 0;
    d.cwiseAbs().maxCoeff(&largest);
    weak.push_back(d(largest) < 0 ? Eigen::Vector3d(-d) : d);  // a reproducible sign
  }
  return weak;
}

std::vector<Eigen::Vector3d> WeakTranslationDirections(const Eigen::Matrix3d& H_tt,
                                                       const std::vector<Eigen::Vector3d>& previous,
                                                       const WeakDirectionParams& params) {
  std::vector<Eigen::Vector3d> weak = WeakTranslationDirections(H_tt, params);
  if (previous.empty() || !H_tt.allFinite()) return weak;
  const double lambda_max =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (H_tt + H_tt.transpose()))
          .eigenvalues()(2);
  // Directions within about 8 degrees of a new one are the same direction.
  constexpr double kSameDirectionCos = 0.99;
  for (const Eigen::Vector3d& d : previous) {
    if (d.dot(H_tt * d) * params.release_condition >= lambda_max) continue;  // released
    bool known = false;
    for (const Eigen::Vector3d& w : weak) known = known || std::abs(w.dot(d)) > kSameDirectionCos;
    if (!known) weak.push_back(d);
  }
  return weak;
}

}  // namespace ealio::lio
