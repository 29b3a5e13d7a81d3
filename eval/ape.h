// Absolute pose error of an aligned estimate against its associated reference, as evo_ape:
//   translation (m):  e_k = |p_est,k - p_ref,k|                     (--pose_relation trans_part)
//   rotation (deg):   e_k = angle(R_ref,k^T R_est,k) in [0, 180]     (--pose_relation angle_deg)
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "core/types.h"
#include "eval/statistics.h"

namespace ealio::eval {

struct ApeResult {
  std::vector<double> trans_error;    // m, one per associated pose
  std::vector<double> rot_error_deg;  // deg, one per associated pose
  ErrorStats trans;
  ErrorStats rot_deg;
};

// The rotation angle of a^-1 b in degrees, in [0, 180], accurate near 0 (atan2 of the
// quaternion's vector and scalar parts rather than acos of the trace).
double RotationAngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// `est` (aligned) and `ref` are associated pose by pose. Throws EvalError on empty or
// unequal inputs.
ApeResult ComputeApe(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref);

}  // namespace ealio::eval
