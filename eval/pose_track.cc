#include "eval/pose_track.h"

namespace ealio::eval {

StampedPose PoseTrack::At(double t) {
  while (k_ + 2 < poses_.size() && poses_[k_ + 1].time <= t) ++k_;
  while (k_ > 0 && poses_[k_].time > t) --k_;
  const StampedPose& a = poses_[k_];
  const StampedPose& b = poses_[k_ + 1];
  const double f = (t - a.time) / (b.time - a.time);
  StampedPose out;
  out.time = t;
  out.p = a.p + f * (b.p - a.p);
  out.q = a.q.slerp(f, b.q);
  return out;
}

Eigen::Vector3d PoseTrack::SegmentVelocity() const {
  return (poses_[k_ + 1].p - poses_[k_].p) / (poses_[k_ + 1].time - poses_[k_].time);
}

}  // namespace ealio::eval
