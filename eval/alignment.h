// Alignment of an estimated trajectory to its reference before APE, as evo offers it:
//   kSe3    evo's -a:   the rigid transform of Umeyama's method (no scale),
//   kSim3   evo's -as:  Umeyama's similarity (rotation, translation and scale),
//   kOrigin evo's --align_origin: the first estimated pose is moved onto the first reference
//           pose, T = T_ref0 * T_est0^-1 (the choice of the iG-LIO paper for BotanicGarden),
//   kNone   the trajectories are compared as they are.
// The alignment is applied on the left, in the world frame: p' = s R p + t, R' = R R_est.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"

namespace ealio::eval {

enum class AlignMode { kNone, kOrigin, kSe3, kSim3 };

// "none", "origin", "se3", "sim3" <-> AlignMode. Parse throws EvalError(kBadParameter).
AlignMode ParseAlignMode(const std::string& name);
const char* ToString(AlignMode mode);

// A similarity transform x -> s R x + t.
struct Sim3 {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;

  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return s * (R * x) + t; }
};

// Umeyama (1991), "Least-squares estimation of transformation parameters between two point
// patterns": the (s,) R, t minimising sum_i |dst_i - (s R src_i + t)|^2, with the reflection
// fix (the last singular direction flipped when det(U) det(V) < 0) so that R is a rotation.
// Throws EvalError(kDegenerate) if fewer than 3 points are given, the columns differ in number,
// or the cross-covariance has rank < 2 (collinear or coincident points: R not determined).
Sim3 Umeyama(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, bool with_scale);

// The alignment that maps `est` onto `ref` (associated: est[k] belongs to ref[k]).
Sim3 ComputeAlignment(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref,
                      AlignMode mode);

// Every pose of `traj` moved by T on the left.
std::vector<StampedPose> ApplyAlignment(const Sim3& T, const std::vector<StampedPose>& traj);

}  // namespace ealio::eval
