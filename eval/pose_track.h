// A trajectory read at any time inside its span: positions linearly, attitudes by slerp
// between the two poses around the time. Each call walks on from the segment the last one
// used, so times that mostly increase (an IMU stream, a scan's points) cost O(1) each.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"

namespace ealio::eval {

class PoseTrack {
 public:
  // Keeps a reference to `poses` (at least two, in time order).
  explicit PoseTrack(const std::vector<StampedPose>& poses) : poses_(poses) {}

  // Requires poses.front().time <= t <= poses.back().time.
  StampedPose At(double t);
  // The mean velocity over the segment At last interpolated in.
  Eigen::Vector3d SegmentVelocity() const;
  double start_time() const { return poses_.front().time; }
  double end_time() const { return poses_.back().time; }

 private:
  const std::vector<StampedPose>& poses_;
  std::size_t k_ = 0;  // the segment [k_, k_ + 1] last used
};

}  // namespace ealio::eval
