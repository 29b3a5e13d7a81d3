// Shape of a point distribution from its 3x3 covariance: eigen-decomposition, plane normal,
// planarity, and the plane-like regularisation GICP uses.
#pragma once

#include <Eigen/Core>

namespace ealio::mapping {

// Eigen-decomposition of a covariance, eigenvalues ascending (lambda_min first).
struct SurfaceShape {
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  Eigen::Matrix3d eigenvectors = Eigen::Matrix3d::Identity();  // columns match eigenvalues
  // Unit normal of the best-fit plane: the eigenvector of the smallest eigenvalue. Its sign
  // is whatever the solver returned; callers that need an orientation choose it.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  // 1 - lambda_min / lambda_mid, in [0, 1]: 1 for points on a plane, 0 for a line, a blob
  // or a degenerate (all-zero) covariance. Unlike (lambda_mid - lambda_min) / lambda_max it
  // does not penalise uneven sampling within the plane (scan lines, a region cut by the
  // scan's edge), so only the thickness off the plane counts.
  double planarity = 0.0;
};

// `fast` selects Eigen's closed-form 3x3 solver (about 5x faster, accurate to ~1e-7 relative,
// used on the per-point hot paths); otherwise the iterative solver (accurate to rounding).
SurfaceShape AnalyzeCovariance(const Eigen::Matrix3d& covariance, bool fast = false);

// The planarity of ascending eigenvalues l0 <= l1 <= l2 (see SurfaceShape::planarity).
double Planarity(const Eigen::Vector3d& ascending_eigenvalues);

// The GICP "plane" regularisation of Segal et al. (2009) as fast_gicp and iG-LIO use it:
// the covariance's eigenvectors kept, its eigenvalues replaced by `plane_eigenvalues`
// (ascending: along the normal first), by default (1e-3, 1, 1) m^2.
Eigen::Matrix3d RegularizeCovariance(const SurfaceShape& shape,
                                     const Eigen::Vector3d& plane_eigenvalues);

// Mean and covariance accumulated from sums taken relative to an anchor point (near the
// points, so the sums stay small and the covariance is numerically stable). The six distinct
// second moments are summed, not the nine entries of the outer product: the products are
// commutative, so the symmetric result is the same to the bit, for two thirds of the work.
class MomentSums {
 public:
  explicit MomentSums(const Eigen::Vector3d& anchor = Eigen::Vector3d::Zero()) : anchor_(anchor) {}
  void Add(const Eigen::Vector3d& p) {
    const double dx = p.x() - anchor_.x();
    const double dy = p.y() - anchor_.y();
    const double dz = p.z() - anchor_.z();
    ++n_;
    sx_ += dx;
    sy_ += dy;
    sz_ += dz;
    sxx_ += dx * dx;
    sxy_ += dx * dy;
    sxz_ += dx * dz;
    syy_ += dy * dy;
    syz_ += dy * dz;
    szz_ += dz * dz;
  }
  int count() const { return n_; }
  Eigen::Vector3d Mean() const { return anchor_ + Eigen::Vector3d(sx_, sy_, sz_) / n_; }
  // Maximum-likelihood covariance (divides by n); needs count() >= 1.
  Eigen::Matrix3d Covariance() const {
    const Eigen::Vector3d m = Eigen::Vector3d(sx_, sy_, sz_) / n_;
    Eigen::Matrix3d second;
    second << sxx_, sxy_, sxz_, sxy_, syy_, syz_, sxz_, syz_, szz_;
    return second / n_ - m * m.transpose();
  }

 private:
  Eigen::Vector3d anchor_;
  int n_ = 0;
  double sx_ = 0.0, sy_ = 0.0, sz_ = 0.0;
  double sxx_ = 0.0, sxy_ = 0.0, sxz_ = 0.0, syy_ = 0.0, syz_ = 0.0, szz_ = 0.0;
};

}  // namespace ealio::mapping
