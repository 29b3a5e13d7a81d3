#include "mapping/covariance.h"

#include <algorithm>

#include <Eigen/Eigenvalues>

namespace ealio::mapping {

double Planarity(const Eigen::Vector3d& l) {
  const double l0 = std::max(l(0), 0.0);  // rounding can leave a tiny negative eigenvalue
  if (!(l(1) > 0.0)) return 0.0;
  return std::clamp(1.0 - l0 / l(1), 0.0, 1.0);
}

SurfaceShape AnalyzeCovariance(const Eigen::Matrix3d& covariance, bool fast) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  if (fast) {
    solver.computeDirect(covariance);
  } else {
    solver.compute(covariance);
  }
  SurfaceShape shape;
  shape.eigenvalues = solver.eigenvalues();
  shape.eigenvectors = solver.eigenvectors();
  shape.normal = shape.eigenvectors.col(0).normalized();
  shape.planarity = Planarity(shape.eigenvalues);
  return shape;
}

Eigen::Matrix3d RegularizeCovariance(const SurfaceShape& shape,
                                     const Eigen::Vector3d& plane_eigenvalues) {
  const Eigen::Matrix3d& u = shape.eigenvectors;
  return u * plane_eigenvalues.asDiagonal() * u.transpose();
}

}  // namespace ealio::mapping
