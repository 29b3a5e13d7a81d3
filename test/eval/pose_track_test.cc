#include "eval/pose_track.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace ealio::eval {
namespace {

std::vector<StampedPose> Track() {
  std::vector<StampedPose> poses;
  for (int i = 0; i < 5; ++i) {
    StampedPose p;
    p.time = 10.0 + i;
    p.p = Eigen::Vector3d(2.0 * i, -i, 0.5);
    p.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()));
    poses.push_back(p);
  }
  return poses;
}

TEST(PoseTrack, InterpolatesPositionLinearlyAndAttitudeBySlerp) {
  const std::vector<StampedPose> poses = Track();
  PoseTrack track(poses);
  const StampedPose p = track.At(11.25);
  EXPECT_NEAR((p.p - Eigen::Vector3d(2.5, -1.25, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(p.q).angle(), 0.125, 1e-12);
  EXPECT_NEAR((track.SegmentVelocity() - Eigen::Vector3d(2.0, -1.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(track.At(10.0).p, poses.front().p);
  EXPECT_EQ(track.At(14.0).p, poses.back().p);
}

// Walking back in time (a scan's first point after the previous scan's end) gives what a
// fresh track gives.
TEST(PoseTrack, BackwardsInTimeAsForwards) {
  const std::vector<StampedPose> poses = Track();
  PoseTrack walked(poses);
  walked.At(13.5);
  const StampedPose back = walked.At(10.75);
  PoseTrack fresh(poses);
  const StampedPose ref = fresh.At(10.75);
  EXPECT_EQ(back.p, ref.p);
  EXPECT_EQ(back.q.coeffs(), ref.q.coeffs());
}

}  // namespace
}  // namespace ealio::eval
