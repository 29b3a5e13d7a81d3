// SO(3) helpers: hat/vee, exponential and logarithm maps, right Jacobian.
//
// Conventions (used everywhere in ealio): rotations act on column vectors, a perturbation
// is applied on the right, R <- R * Exp(dtheta), and Jr is the right Jacobian,
// Exp(phi + dphi) ~= Exp(phi) * Exp(Jr(phi) * dphi).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ealio::so3 {

// [v]x, the skew-symmetric matrix with Hat(a) * b == a.cross(b).
Eigen::Matrix3d Hat(const Eigen::Vector3d& v);

// The inverse of Hat on a skew-symmetric matrix (the antisymmetric part of any matrix).
Eigen::Vector3d Vee(const Eigen::Matrix3d& m);

// Rotation matrix of the rotation vector phi (axis * angle).
Eigen::Matrix3d Exp(const Eigen::Vector3d& phi);

// Unit quaternion of the rotation vector phi.
Eigen::Quaterniond ExpQuat(const Eigen::Vector3d& phi);

// Rotation vector of R, with |phi| in [0, pi]. Accurate near 0 and near pi.
Eigen::Vector3d Log(const Eigen::Matrix3d& R);

// Rotation vector of a unit quaternion (either sign of q gives the same rotation).
Eigen::Vector3d LogQuat(const Eigen::Quaterniond& q);

// Right Jacobian Jr(phi) and its inverse.
Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi);

// The nearest rotation matrix to m (SVD projection), for re-orthonormalising.
Eigen::Matrix3d Orthonormalize(const Eigen::Matrix3d& m);

}  // namespace ealio::so3
