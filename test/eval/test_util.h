// Trajectories shared by the eval tests.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "core/so3.h"
#include "core/types.h"

namespace ealio::eval::testing {

// A smooth 3-D loop with varying attitude, `n` poses at `rate` Hz from `t0`: not planar, so
// every alignment is well determined.
inline std::vector<StampedPose> Loop(int n, double rate = 10.0, double t0 = 1.7e9) {
  std::vector<StampedPose> out;
  for (int k = 0; k < n; ++k) {
    const double s = k / rate;
    StampedPose pose;
    pose.time = t0 + s;
    pose.p = Eigen::Vector3d(20.0 * std::cos(0.1 * s), 15.0 * std::sin(0.13 * s),
                             2.0 * std::sin(0.3 * s));
    pose.q = so3::ExpQuat(Eigen::Vector3d(0.1 * std::sin(0.2 * s), 0.05 * s, 0.3 * std::cos(s)));
    out.push_back(pose);
  }
  return out;
}

// A straight line along x at 1 m per pose, identity attitude, times 0, 1, 2, ...
inline std::vector<StampedPose> Line(int n) {
  std::vector<StampedPose> out;
  for (int k = 0; k < n; ++k) {
    StampedPose pose;
    pose.time = k;
    pose.p = Eigen::Vector3d(k, 0.0, 0.0);
    out.push_back(pose);
  }
  return out;
}

}  // namespace ealio::eval::testing
