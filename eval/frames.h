// The fixed transform between the frame the estimator reports and the frame the ground truth
// is given in. BotanicGarden's ground truth is of the VLP-16 frame while ealio estimates the
// IMU frame, so each estimated pose is mapped as T_world_gt = T_world_imu * T_imu_gt before it
// is compared.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/types.h"

namespace ealio::eval {

// Returns every pose of `traj` right-multiplied by T_est_ref: T_world_ref = T_world_est *
// T_est_ref.
std::vector<StampedPose> ApplyBodyTransform(const std::vector<StampedPose>& traj,
                                            const Eigen::Isometry3d& T_est_ref);

// Parses "x y z qx qy qz qw" (TUM order, whitespace or commas between the numbers) into a
// rigid transform. Throws EvalError(kBadParameter) naming the text if it does not hold exactly
// seven finite numbers or if the quaternion's norm is not within 1e-3 of one (a sign that the
// order is not x y z w or that a value is mistyped); the quaternion is then normalised.
Eigen::Isometry3d ParseExtrinsic(const std::string& text);

// Parses `count` finite numbers separated by whitespace or commas. Throws
// EvalError(kBadParameter) naming `what` and the text otherwise.
std::vector<double> ParseNumbers(const std::string& text, std::size_t count,
                                 const std::string& what);

// Parses "x y z" (whitespace or commas between) with ParseNumbers.
Eigen::Vector3d ParseVector3(const std::string& text, const std::string& what);

}  // namespace ealio::eval
