#include "lio/pose_degeneracy.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "test/mapping/scenes.h"

namespace ealio::lio {
namespace {

OdometryParams FullMode() {
  OdometryParams params;
  ApplyMode(Mode::kFull, &params);
  return params;
}

Eigen::Isometry3d PoseAt(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
  T.translation() = p;
  return T;
}

using mapping::test::SeenFrom;

// Scans of `world` from `start` on, each 0.17 m and 0.05 rad on from the last; the last
// scan's result. The map needs a few scans of 0.5 m centroids before planes fit in it.
PoseDegeneracyResult LastOf(PoseDegeneracy* scorer, const std::vector<Eigen::Vector3d>& world,
                            const Eigen::Vector3d& start, int scans) {
  PoseDegeneracyResult r;
  for (int i = 0; i < scans; ++i) {
    const Eigen::Isometry3d T = PoseAt(start + Eigen::Vector3d(0.17, -0.11, 0.0) * i, 0.05 * i);
    r = scorer->Add(0.5 * i, SeenFrom(world, T), T);
  }
  return r;
}

// A closed room constrains every direction.
TEST(PoseDegeneracyTest, ARoomIsWellConditioned) {
  const auto room = mapping::test::RoomPoints(Eigen::Vector3d(8, 6, 3), 200.0, 1);
  PoseDegeneracy scorer(FullMode());
  const Eigen::Isometry3d a = PoseAt({4.0, 3.0, 1.5}, 0.0);
  const PoseDegeneracyResult first = scorer.Add(0.0, SeenFrom(room, a), a);
  EXPECT_FALSE(first.assessed);  // nothing to match yet
  EXPECT_GT(first.points_downsampled, 100);
  EXPECT_FALSE(scorer.map().empty());
  const PoseDegeneracyResult second = LastOf(&scorer, room, {3.6, 3.2, 1.5}, 5);
  ASSERT_TRUE(second.assessed);
  EXPECT_GT(second.point_to_plane, 100);
  EXPECT_GT(second.angle, 50);
  EXPECT_LT(second.assessment.translation.kappa, 10.0);
  EXPECT_LT(second.assessment.rotation.kappa, 10.0);
  EXPECT_GT(second.assessment.s_deg, 0.8);
}

// A corridor without end walls leaves its axis unconstrained: kappa_t passes 100 (not
// infinity: planes fitted across its corners say a little along the axis) and the weakest
// translation direction is the axis.
TEST(PoseDegeneracyTest, ACorridorIsDegenerateAlongItsAxis) {
  auto corridor = mapping::test::RoomPoints(Eigen::Vector3d(60, 3, 3), 200.0, 2);
  corridor.erase(
      std::remove_if(corridor.begin(), corridor.end(),
                     [](const Eigen::Vector3d& p) { return p.x() < 1e-9 || p.x() > 60 - 1e-9; }),
      corridor.end());
  PoseDegeneracy scorer(FullMode());
  const PoseDegeneracyResult r = LastOf(&scorer, corridor, {30.0, 1.7, 1.5}, 5);
  ASSERT_TRUE(r.assessed);
  EXPECT_GT(r.assessment.translation.kappa, 100.0);
  EXPECT_GT(std::abs(r.assessment.translation.weakest_direction.x()), 0.99);

  PoseDegeneracy room_scorer(FullMode());
  const auto room = mapping::test::RoomPoints(Eigen::Vector3d(8, 6, 3), 200.0, 1);
  EXPECT_LT(r.assessment.s_deg, LastOf(&room_scorer, room, {3.6, 3.2, 1.5}, 5).assessment.s_deg);
}

// The baseline's Hessian has no angle residuals, and then no angle score.
TEST(PoseDegeneracyTest, TheBaselineHasNoAngleScore) {
  OdometryParams params;
  ApplyMode(Mode::kBaseline, &params);
  const auto room = mapping::test::RoomPoints(Eigen::Vector3d(8, 6, 3), 200.0, 3);
  PoseDegeneracy scorer(params);
  const PoseDegeneracyResult r = LastOf(&scorer, room, {3.6, 3.2, 1.5}, 5);
  ASSERT_TRUE(r.assessed);
  EXPECT_EQ(r.angle, 0);
  EXPECT_FALSE(r.assessment.s_angle.has_value());
}

// min_correspondences counts the matches that constrain the position: a scan with fewer
// point-to-plane and GICP matches is not used, however many angle residuals it has.
TEST(PoseDegeneracyTest, AngleResidualsDoNotCountAsMatches) {
  const auto room = mapping::test::RoomPoints(Eigen::Vector3d(8, 6, 3), 200.0, 5);
  PoseDegeneracy reference(FullMode());
  const PoseDegeneracyResult r = LastOf(&reference, room, {3.6, 3.2, 1.5}, 5);
  ASSERT_TRUE(r.assessed);
  const int position = r.point_to_plane + r.gicp;
  ASSERT_GT(r.angle, 1);
  OdometryParams params = FullMode();
  params.estimator.min_correspondences = position + 1;  // below position + angle
  PoseDegeneracy strict(params);
  EXPECT_FALSE(LastOf(&strict, room, {3.6, 3.2, 1.5}, 5).assessed);
  params.estimator.min_correspondences = position;
  PoseDegeneracy enough(params);
  EXPECT_TRUE(LastOf(&enough, room, {3.6, 3.2, 1.5}, 5).assessed);
}

}  // namespace
}  // namespace ealio::lio
