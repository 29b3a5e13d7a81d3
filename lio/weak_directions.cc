#include "lio/weak_directions.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace ealio::lio {
namespace {

// Directions within about 8 degrees of each other are the same direction.
constexpr double kSameDirectionCos = 0.99;

// d or -d: its largest-magnitude component positive.
Eigen::Vector3d ReproducibleSign(const Eigen::Vector3d& d) {
  int largest = 0;
  d.cwiseAbs().maxCoeff(&largest);
  return d(largest) < 0 ? Eigen::Vector3d(-d) : d;
}

bool IsAmong(const Eigen::Vector3d& d, const std::vector<Eigen::Vector3d>& directions) {
  for (const Eigen::Vector3d& w : directions) {
    if (std::abs(w.dot(d)) > kSameDirectionCos) return true;
  }
  return false;
}

}  // namespace

void Validate(const WeakDirectionParams& params) {
  if (!std::isfinite(params.max_condition) || !(params.max_condition > 1.0)) {
    throw std::invalid_argument("weak_directions.max_condition must be finite and > 1");
  }
  if (!std::isfinite(params.release_condition) || !(params.release_condition > 1.0) ||
      params.release_condition > params.max_condition) {
    throw std::invalid_argument(
        "weak_directions.release_condition must be in (1, weak_directions.max_condition]");
  }
  if (!std::isfinite(params.max_noise_share) || params.max_noise_share < 0.0) {
    throw std::invalid_argument("weak_directions.max_noise_share must be finite and >= 0");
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
    weak.push_back(ReproducibleSign(eig.eigenvectors().col(i)));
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
  for (const Eigen::Vector3d& d : previous) {
    if (d.dot(H_tt * d) * params.release_condition >= lambda_max) continue;  // released
    AddDirection(d, &weak);
  }
  return weak;
}

double NoiseShare(const Eigen::Matrix3d& H, const Eigen::Matrix3d& N, Eigen::Vector3d* direction) {
  const double unknown = std::numeric_limits<double>::quiet_NaN();
  if (N.isZero(0.0) || !H.allFinite() || !N.allFinite()) return unknown;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (H + H.transpose()));
  const double weakest = eig.eigenvalues()(0);
  if (!(weakest > 0.0)) return unknown;
  const Eigen::Vector3d d = eig.eigenvectors().col(0);
  if (direction != nullptr) *direction = ReproducibleSign(d);
  return d.dot(N * d) / weakest;
}

std::optional<Eigen::Vector3d> NoiseWeakDirection(const Eigen::Matrix3d& H,
                                                  const Eigen::Matrix3d& N,
                                                  const std::vector<Eigen::Vector3d>& previous,
                                                  const WeakDirectionParams& params) {
  if (!(params.max_noise_share > 0.0)) return std::nullopt;
  Eigen::Vector3d d;
  const double share = NoiseShare(H, N, &d);
  if (!std::isfinite(share)) return std::nullopt;
  const double bound = IsAmong(d, previous) ? 0.5 * params.max_noise_share : params.max_noise_share;
  if (share < bound) return std::nullopt;
  return d;
}

void AddDirection(const Eigen::Vector3d& d, std::vector<Eigen::Vector3d>* directions) {
  if (!IsAmong(d, *directions)) directions->push_back(d);
}

}  // namespace ealio::lio
