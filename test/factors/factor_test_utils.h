// Helpers shared by the factor tests: random states and the tangent-space Jacobian check.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/pose.h"
#include "core/so3.h"

namespace ealio::factors::testing {

inline Eigen::Vector3d RandomVector(std::mt19937* rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

inline Eigen::Vector3d RandomUnit(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(*rng), n(*rng), n(*rng));
  return v.normalized();
}

inline Eigen::Quaterniond RandomRotation(std::mt19937* rng) {
  std::uniform_real_distribution<double> angle(0.0, 3.0);
  return so3::ExpQuat(angle(*rng) * RandomUnit(rng));
}

inline std::vector<double> RandomPose(std::mt19937* rng) {
  std::vector<double> pose(kPoseSize);
  SetPose(RandomVector(rng, 10.0), RandomRotation(rng), pose.data());
  return pose;
}

// A random symmetric positive definite matrix with eigenvalues in [lo, hi].
inline Eigen::Matrix3d RandomCovariance(std::mt19937* rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  const Eigen::Matrix3d V = RandomRotation(rng).toRotationMatrix();
  return V * Eigen::Vector3d(u(*rng), u(*rng), u(*rng)).asDiagonal() * V.transpose();
}

// The cost function seen as a function of tangent perturbations delta_b around a base point,
// x_b = Plus(base_b, delta_b); its analytic Jacobian is the wrapped one times PlusJacobian,
// which for ealio's pose manifold is the tangent Jacobian in the first 6 columns. At
// delta = 0, GradientChecker then compares that against numeric differences of the real map
// delta -> f(Plus(x, delta)), i.e. the true tangent Jacobian.
class TangentCostFunction : public ceres::CostFunction {
 public:
  TangentCostFunction(const ceres::CostFunction* f, std::vector<const ceres::Manifold*> manifolds,
                      std::vector<std::vector<double>> base);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const ceres::CostFunction* f_;
  std::vector<const ceres::Manifold*> manifolds_;
  std::vector<std::vector<double>> base_;
};

struct JacobianReport {
  bool evaluated = false;         // the cost function returned true
  double max_relative_error = 0;  // over blocks: |J_analytic - J_numeric|_F / |J_numeric|_F
  double residual_mismatch = 0;   // |r(with Jacobians) - r(without)|
  std::string log;
};

// Compares f's analytic tangent Jacobians with numeric ones (ceres::GradientChecker, Ridders'
// method) at the point x (one vector per parameter block; manifolds nullptr = Euclidean).
JacobianReport CheckJacobians(const ceres::CostFunction& f,
                              const std::vector<const ceres::Manifold*>& manifolds,
                              const std::vector<std::vector<double>>& x);

using TestRowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

inline TangentCostFunction::TangentCostFunction(const ceres::CostFunction* f,
                                                std::vector<const ceres::Manifold*> manifolds,
                                                std::vector<std::vector<double>> base)
    : f_(f), manifolds_(std::move(manifolds)), base_(std::move(base)) {
  set_num_residuals(f->num_residuals());
  for (size_t b = 0; b < base_.size(); ++b) {
    const int size = manifolds_[b] ? manifolds_[b]->TangentSize() : f->parameter_block_sizes()[b];
    mutable_parameter_block_sizes()->push_back(size);
  }
}

inline bool TangentCostFunction::Evaluate(double const* const* parameters, double* residuals,
                                          double** jacobians) const {
  const size_t n = base_.size();
  std::vector<std::vector<double>> x(n);
  std::vector<const double*> x_ptrs(n);
  for (size_t b = 0; b < n; ++b) {
    x[b] = base_[b];
    if (manifolds_[b] != nullptr) {
      manifolds_[b]->Plus(base_[b].data(), parameters[b], x[b].data());
    } else {
      for (size_t i = 0; i < x[b].size(); ++i) x[b][i] += parameters[b][i];
    }
    x_ptrs[b] = x[b].data();
  }
  if (jacobians == nullptr) return f_->Evaluate(x_ptrs.data(), residuals, nullptr);
  const int rows = num_residuals();
  std::vector<TestRowMatrix> ambient(n);
  std::vector<double*> ambient_ptrs(n);
  for (size_t b = 0; b < n; ++b) {
    ambient[b].resize(rows, static_cast<int>(base_[b].size()));
    ambient_ptrs[b] = ambient[b].data();
  }
  if (!f_->Evaluate(x_ptrs.data(), residuals, ambient_ptrs.data())) return false;
  for (size_t b = 0; b < n; ++b) {
    if (jacobians[b] == nullptr) continue;
    TestRowMatrix J = ambient[b];
    if (manifolds_[b] != nullptr) {
      TestRowMatrix P(base_[b].size(), manifolds_[b]->TangentSize());
      manifolds_[b]->PlusJacobian(x[b].data(), P.data());
      J = ambient[b] * P;
    }
    Eigen::Map<TestRowMatrix>(jacobians[b], J.rows(), J.cols()) = J;
  }
  return true;
}

inline JacobianReport CheckJacobians(const ceres::CostFunction& f,
                                     const std::vector<const ceres::Manifold*>& manifolds,
                                     const std::vector<std::vector<double>>& x) {
  const TangentCostFunction tangent(&f, manifolds, x);
  std::vector<std::vector<double>> zero;
  std::vector<const double*> zero_ptrs;
  for (int size : tangent.parameter_block_sizes()) zero.emplace_back(size, 0.0);
  for (const auto& z : zero) zero_ptrs.push_back(z.data());

  ceres::NumericDiffOptions options;
  const std::vector<const ceres::Manifold*> euclidean(x.size(), nullptr);
  const ceres::GradientChecker checker(&tangent, &euclidean, options);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(zero_ptrs.data(), 1e-6, &results);  // its per-entry verdict is not used

  JacobianReport report;
  report.evaluated = results.return_value;
  report.log = results.error_log;
  for (size_t b = 0; b < results.local_jacobians.size(); ++b) {
    const Eigen::MatrixXd& Ja = results.local_jacobians[b];
    const Eigen::MatrixXd& Jn = results.local_numeric_jacobians[b];
    // Relative to the block's scale, with a floor so that a block that is zero in truth
    // (translation for the angle residual) is compared in absolute terms.
    const double scale = std::max(Jn.norm(), 1e-6);
    report.max_relative_error = std::max(report.max_relative_error, (Ja - Jn).norm() / scale);
  }
  std::vector<double> r0(f.num_residuals());
  tangent.Evaluate(zero_ptrs.data(), r0.data(), nullptr);
  report.residual_mismatch = 0.0;
  for (size_t i = 0; i < r0.size(); ++i) {
    report.residual_mismatch =
        std::max(report.residual_mismatch, std::abs(r0[i] - results.residuals[i]));
  }
  return report;
}

}  // namespace ealio::factors::testing
