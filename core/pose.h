// The estimator's parameter-block and tangent-space conventions, stated once.
//
// Pose parameter block: 7 doubles [p(3), q(4: x y z w)] = T_world_imu.
// Speed-bias block:     9 doubles [v(3), b_a(3), b_g(3)].
// Tangent of a pose:    6 doubles [dp(3), dtheta(3)]  -- translation first, rotation second,
//                       in the same order as the parameter block stores them.
// Perturbation:         p <- p + dp,  R <- R * Exp(dtheta)  (right perturbation).
//
// Cost functions write their Jacobian w.r.t. the pose directly in tangent coordinates into
// the first 6 columns of the 7-column block (the 7th is zero), and the pose manifold's
// PlusJacobian is [I6; 0]. Hence sum(J^T J) read off Ceres is the 6x6 tangent Hessian, with
// H_tt = H.block<3,3>(kPos, kPos) and H_rr = H.block<3,3>(kRot, kRot).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ealio {

constexpr int kPoseSize = 7;       // [p, q(x y z w)]
constexpr int kPoseTangent = 6;    // [dp, dtheta]
constexpr int kSpeedBiasSize = 9;  // [v, b_a, b_g]
constexpr int kPos = 0;            // offset of dp in the pose tangent
constexpr int kRot = 3;            // offset of dtheta in the pose tangent

// Views of a pose parameter block.
inline Eigen::Map<const Eigen::Vector3d> PosePosition(const double* pose) {
  return Eigen::Map<const Eigen::Vector3d>(pose);
}
inline Eigen::Map<const Eigen::Quaterniond> PoseRotation(const double* pose) {
  return Eigen::Map<const Eigen::Quaterniond>(pose + 3);  // Eigen stores x y z w too
}

// Writes p and q into a 7-double pose block.
inline void SetPose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, double* pose) {
  // Named maps: `Eigen::Map<Eigen::Vector3d>(pose) = p;` would declare a variable `pose`.
  Eigen::Map<Eigen::Vector3d> position(pose);
  Eigen::Map<Eigen::Quaterniond> rotation(pose + 3);
  position = p;
  rotation = q.normalized();
}

}  // namespace ealio
