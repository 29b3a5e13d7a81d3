// The normal-vector angle residual of the paper (Sec. III-B, eqs. (2)-(7)).
//
// What the vectors are in ealio. The paper's d1 = R (q_i^L - q^L) = R dq is a body-frame
// direction that the pose only rotates (translation cancels). We take dq to be the scan's own
// local surface normal at the point, in the body frame: estimated from the scan at several
// radii and kept only where they agree (the paper's "local normal-vector constraints",
// mapping/'s multi-radius normals). d2 is the unit normal of the map plane fitted at the
// correspondence, in the world frame. The residual asks the rotated scan normal to be parallel
// to the map normal, so it constrains rotation only; its Jacobian w.r.t. translation is zero.
//
// Normals have no sign: d2 is flipped at construction so that u . d2 >= 0 at the linearisation
// rotation. |d1| = |dq| near zero leaves u undefined, so such inputs are rejected at
// construction (below AngleParams::min_direction_norm).
//
// Two variants (AngleResidualType):
//  kPaperDot: e = w (1 - u . d2), 1 residual, eq. (3), the Jacobian of eq. (7) as written. Its
//             gradient vanishes as e -> 0 (it is quadratic in the angle there).
//  kCross:    e = w (u x d2), 3 residuals (rank 2), |e| = w sin(angle); its Jacobian stays
//             full rank 2 at alignment, so Gauss-Newton sees the constraint at the optimum.
#pragma once

#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "factors/point_factor.h"

namespace ealio::factors {

enum class AngleResidualType { kPaperDot, kCross };

struct AngleParams {
  AngleResidualType type = AngleResidualType::kPaperDot;
  double weight = 1.0;
  double min_direction_norm = 1e-6;  // |dq| below this is rejected
};

// One angle observation: the body-frame direction dq and the world-frame map normal d2.
struct AngleObservation {
  Eigen::Vector3d direction_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_map = Eigen::Vector3d::Zero();
};

// The validated, sign-fixed geometry shared by both variants.
class AngleGeometry {
 public:
  // Throws std::invalid_argument on non-finite input, |dq| < min_direction_norm, a zero map
  // normal or a negative weight.
  AngleGeometry(const AngleObservation& obs, const Eigen::Matrix3d& R_world_imu_lin,
                const AngleParams& params);

  const Eigen::Vector3d& direction_body() const { return dq_; }
  const Eigen::Vector3d& normal_map() const { return d2_; }  // unit, sign-fixed
  double inverse_norm() const { return inv_norm_; }          // 1 / |d1| = 1 / |dq|
  double weight() const { return weight_; }

 private:
  Eigen::Vector3d dq_;
  Eigen::Vector3d d2_;
  double inv_norm_;
  double weight_;
};

// e = w (1 - u . d2).
class AngleTerm {
 public:
  static constexpr int kResiduals = 1;
  explicit AngleTerm(const AngleGeometry& geometry) : g_(geometry) {}
  void Evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double* residual,
                double* jacobian) const;

 private:
  AngleGeometry g_;
};

// e = w (u x d2).
class AngleCrossTerm {
 public:
  static constexpr int kResiduals = 3;
  explicit AngleCrossTerm(const AngleGeometry& geometry) : g_(geometry) {}
  void Evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double* residual,
                double* jacobian) const;

 private:
  AngleGeometry g_;
};

using AngleFactor = PointFactor<AngleTerm>;
using AngleCrossFactor = PointFactor<AngleCrossTerm>;
using AngleBatchFactor = BatchFactor<AngleTerm>;
using AngleCrossBatchFactor = BatchFactor<AngleCrossTerm>;

// A new per-point factor of the variant params.type (caller owns it).
ceres::CostFunction* CreateAngleFactor(const AngleObservation& obs,
                                       const Eigen::Matrix3d& R_world_imu_lin,
                                       const AngleParams& params = {});

// A new batched factor of the variant params.type over all observations (caller owns it).
// Throws std::invalid_argument on an empty list or on any invalid observation.
ceres::CostFunction* CreateAngleBatchFactor(const std::vector<AngleObservation>& obs,
                                            const Eigen::Matrix3d& R_world_imu_lin,
                                            const AngleParams& params = {});

}  // namespace ealio::factors
