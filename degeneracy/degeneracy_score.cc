#include "degeneracy/degeneracy_score.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>

#include "core/pose.h"
#include "degeneracy/degeneracy_error.h"

namespace ealio::degeneracy {
namespace {

void RequireInRange(double value, double lo, double hi, const char* name) {
  if (!(value >= lo && value <= hi)) {
    throw DegeneracyError(std::string("DegeneracyParams.") + name + " = " + std::to_string(value) +
                          " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

// Fixes the sign of an eigenvector so the same block always gives the same vector.
Eigen::Vector3d CanonicalSign(const Eigen::Vector3d& v) {
  Eigen::Index largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  return v(largest) < 0.0 ? Eigen::Vector3d(-v) : v;
}

}  // namespace

void Validate(const DegeneracyParams& params) {
  RequireInRange(params.alpha, 0.0, 1.0, "alpha");
  RequireInRange(params.gamma, 0.0, 1.0, "gamma");
  if (!(params.epsilon > 0.0 && std::isfinite(params.epsilon))) {
    throw DegeneracyError("DegeneracyParams.epsilon = " + std::to_string(params.epsilon) +
                          " must be positive and finite");
  }
  if (!(params.log_decades > 0.0 && std::isfinite(params.log_decades))) {
    throw DegeneracyError("DegeneracyParams.log_decades = " + std::to_string(params.log_decades) +
                          " must be positive and finite");
  }
}

BlockConditioning AnalyzeBlock(const Eigen::Matrix3d& block, double epsilon) {
  if (!block.allFinite()) throw DegeneracyError("Hessian block has a non-finite entry");
  // The paper computes kappa by SVD. The blocks of J^T J are symmetric PSD, so their singular
  // values are |eigenvalues| and the singular vectors are eigenvectors; the self-adjoint solver
  // gives the same numbers with less work (and |.| keeps round-off negatives as SVD would).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (block + block.transpose()));
  if (eig.info() != Eigen::Success) throw DegeneracyError("eigen-decomposition of a block failed");
  const Eigen::Vector3d magnitude = eig.eigenvalues().cwiseAbs();
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return magnitude(a) > magnitude(b); });
  BlockConditioning out;
  out.singular_values =
      Eigen::Vector3d(magnitude(order[0]), magnitude(order[1]), magnitude(order[2]));
  out.weakest_direction = CanonicalSign(eig.eigenvectors().col(order[2]));
  const double lambda_max = out.singular_values(0);
  const double lambda_min = out.singular_values(2);
  // Eq. (10), with the no-information guard documented in the header.
  out.kappa = lambda_max < epsilon ? std::numeric_limits<double>::infinity()
                                   : lambda_max / std::max(lambda_min, epsilon);
  return out;
}

double ConditionScore(double kappa, const DegeneracyParams& params) {
  if (std::isnan(kappa) || kappa < 0.0) {
    throw DegeneracyError("condition number " + std::to_string(kappa) + " is not >= 0");
  }
  const double k = std::max(kappa, 1.0);
  switch (params.mapping) {
    case ScoreMapping::kObservability:
      return std::exp(-(1.0 - 1.0 / k));  // 1 - eq. (11): decreasing, (1/e, 1]
    case ScoreMapping::kLiteral:
      return 1.0 - std::exp(-(1.0 - 1.0 / k));  // eq. (11) as printed: increasing
    case ScoreMapping::kLogObservability:
      return std::exp(-std::log10(k) / params.log_decades);
  }
  throw DegeneracyError("unknown ScoreMapping value");
}

double AngleScore(double mean_angle_residual) {
  if (!(mean_angle_residual >= 0.0 && std::isfinite(mean_angle_residual))) {
    throw DegeneracyError("mean angle residual " + std::to_string(mean_angle_residual) +
                          " must be finite and >= 0 (e_theta = 1 - u.d2 is in [0, 2])");
  }
  return std::exp(-mean_angle_residual);  // eq. (14)
}

DegeneracyAssessment AssessDegeneracy(const Eigen::Matrix<double, 6, 6>& hessian,
                                      const std::optional<double>& mean_angle_residual,
                                      const DegeneracyParams& params) {
  Validate(params);
  if (!hessian.allFinite()) throw DegeneracyError("Hessian has a non-finite entry");
  const double asymmetry = (hessian - hessian.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > 1e-9 * std::max(1.0, hessian.cwiseAbs().maxCoeff())) {
    throw DegeneracyError("Hessian is not symmetric (max |H - H^T| = " + std::to_string(asymmetry) +
                          ")");
  }
  DegeneracyAssessment a;
  // Eq. (9): the diagonal blocks, in the tangent order of core/pose.h.
  a.rotation = AnalyzeBlock(hessian.block<3, 3>(kRot, kRot), params.epsilon);
  a.translation = AnalyzeBlock(hessian.block<3, 3>(kPos, kPos), params.epsilon);
  a.s_r = ConditionScore(a.rotation.kappa, params);
  a.s_t = ConditionScore(a.translation.kappa, params);
  a.s_struct = params.alpha * a.s_r + (1.0 - params.alpha) * a.s_t;  // eq. (12)
  if (mean_angle_residual.has_value()) {
    a.s_angle = AngleScore(*mean_angle_residual);
    a.s_deg = params.gamma * a.s_struct + (1.0 - params.gamma) * *a.s_angle;  // eq. (15)
  } else {
    a.s_deg = a.s_struct;
  }
  PoseUncertainty(hessian, params.epsilon, &a.sigma_translation, &a.sigma_rotation);
  return a;
}

void PoseUncertainty(const Eigen::Matrix<double, 6, 6>& hessian, double epsilon,
                     double* sigma_translation, double* sigma_rotation) {
  *sigma_translation = *sigma_rotation = std::numeric_limits<double>::infinity();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(hessian);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()(0) > epsilon)) return;
  const Eigen::Matrix<double, 6, 6> covariance = eig.eigenvectors() *
                                                 eig.eigenvalues().cwiseInverse().asDiagonal() *
                                                 eig.eigenvectors().transpose();
  const auto largest = [&](int offset) {
    const Eigen::Matrix3d block = covariance.block<3, 3>(offset, offset);
    return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(block).eigenvalues()(2));
  };
  *sigma_translation = largest(kPos);
  *sigma_rotation = largest(kRot);
}

}  // namespace ealio::degeneracy
