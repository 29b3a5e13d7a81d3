// The geometry tells the truth: the point-to-plane Hessians of a closed room, a long corridor
// and a single plane, at the true pose, have the conditioning and weakest directions the scene
// implies, and the scores rank the scenes the right way under every observability mapping.
#include <cmath>

#include <gtest/gtest.h>

#include "core/pose.h"
#include "core/so3.h"
#include "degeneracy/degeneracy_score.h"
#include "degeneracy/map_update_policy.h"
#include "test/degeneracy/scenes.h"

namespace ealio::degeneracy {
namespace {

using testing::Scene;
using Hessian6 = Eigen::Matrix<double, 6, 6>;

DegeneracyParams WithMapping(ScoreMapping mapping) {
  DegeneracyParams p;
  p.mapping = mapping;
  return p;
}

// The factors' analytic Jacobian agrees with the textbook J = [n^T, -n^T R [p]x].
TEST(Geometry, FactorJacobianIsTheTextbookPointToPlaneJacobian) {
  const Scene room = testing::ClosedRoom(200);
  Hessian6 H = Hessian6::Zero();
  for (const testing::PlanePoint& pt : room.points) {
    Eigen::Matrix<double, 1, 6> J;
    J.segment<3>(kPos) = pt.normal_world.transpose();
    J.segment<3>(kRot) = -pt.normal_world.transpose() * room.R_world_imu * so3::Hat(room.Body(pt));
    H += J.transpose() * J;
  }
  EXPECT_LT((H - testing::PointToPlaneHessian(room)).norm(), 1e-9 * H.norm());
}

TEST(Geometry, ClosedRoomIsWellConditioned) {
  const Scene room = testing::ClosedRoom();
  ASSERT_GT(room.points.size(), 2500u);
  const DegeneracyAssessment a = AssessDegeneracy(testing::PointToPlaneHessian(room), 0.0);
  EXPECT_LT(a.translation.kappa, 5.0);
  EXPECT_LT(a.rotation.kappa, 5.0);
}

// Translation along the corridor is unconstrained: the weakest translation direction of H_tt
// is the corridor's axis (in the world frame, as dp is).
TEST(Geometry, CorridorWeakestTranslationIsItsAxis) {
  const Scene corridor = testing::Corridor();
  const DegeneracyAssessment a = AssessDegeneracy(testing::PointToPlaneHessian(corridor), 0.0);
  const Eigen::Vector3d axis = corridor.R_world_scene * Eigen::Vector3d::UnitX();
  EXPECT_GT(std::abs(a.translation.weakest_direction.dot(axis)), 0.95);
  EXPECT_GT(a.translation.kappa, 1e6);
  EXPECT_LT(a.rotation.kappa, 20.0);  // the walls, floor and ceiling hold every rotation
}

// A single plane leaves in-plane translation (two directions) and rotation about its normal
// (yaw, a body-frame axis R^T n since dtheta is a right perturbation) unconstrained.
TEST(Geometry, FlatPlaneLeavesInPlaneTranslationAndYawFree) {
  const Scene plane = testing::FlatPlane();
  const DegeneracyAssessment a = AssessDegeneracy(testing::PointToPlaneHessian(plane), 0.0);
  const Eigen::Vector3d n_world = plane.R_world_scene * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d n_body = plane.R_world_imu.transpose() * n_world;
  EXPECT_LT(a.translation.singular_values(1), 1e-9 * a.translation.singular_values(0));
  EXPECT_NEAR(std::abs(a.translation.weakest_direction.dot(n_world)), 0.0, 1e-6);
  EXPECT_GT(std::abs(a.rotation.weakest_direction.dot(n_body)), 0.95);
  EXPECT_GT(a.rotation.kappa, 1e6);
  EXPECT_GT(a.translation.kappa, 1e6);
}

class GeometryByMapping : public ::testing::TestWithParam<ScoreMapping> {};

// Under every observability mapping: room > corridor and room > plane, on s_struct and on
// s_deg alike (equal angle residuals), and the recommended gate passes only the room.
TEST_P(GeometryByMapping, ScoresRankRoomAboveCorridorAndPlane) {
  const DegeneracyParams params = WithMapping(GetParam());
  const MapUpdatePolicy policy(RecommendedMapUpdateParams(GetParam()));
  for (double e_theta : {0.0, 0.02}) {
    const DegeneracyAssessment room =
        AssessDegeneracy(testing::PointToPlaneHessian(testing::ClosedRoom()), e_theta, params);
    const DegeneracyAssessment corridor =
        AssessDegeneracy(testing::PointToPlaneHessian(testing::Corridor()), e_theta, params);
    const DegeneracyAssessment plane =
        AssessDegeneracy(testing::PointToPlaneHessian(testing::FlatPlane()), e_theta, params);
    EXPECT_GT(room.s_struct, corridor.s_struct);
    EXPECT_GT(room.s_struct, plane.s_struct);
    EXPECT_GT(room.s_deg, corridor.s_deg);
    EXPECT_GT(room.s_deg, plane.s_deg);
    EXPECT_TRUE(policy.FrameAccepted(room.s_deg)) << room.s_deg;
    EXPECT_FALSE(policy.FrameAccepted(corridor.s_deg)) << corridor.s_deg;
    EXPECT_FALSE(policy.FrameAccepted(plane.s_deg)) << plane.s_deg;
  }
}

INSTANTIATE_TEST_SUITE_P(Mappings, GeometryByMapping,
                         ::testing::Values(ScoreMapping::kObservability,
                                           ScoreMapping::kLogObservability));

// The printed eq. (11) ranks the scenes backwards: the degenerate ones score higher.
TEST(Geometry, LiteralMappingRanksDegenerateScenesHigher) {
  const DegeneracyParams params = WithMapping(ScoreMapping::kLiteral);
  const double room =
      AssessDegeneracy(testing::PointToPlaneHessian(testing::ClosedRoom()), 0.0, params).s_deg;
  const double corridor =
      AssessDegeneracy(testing::PointToPlaneHessian(testing::Corridor()), 0.0, params).s_deg;
  const double plane =
      AssessDegeneracy(testing::PointToPlaneHessian(testing::FlatPlane()), 0.0, params).s_deg;
  EXPECT_LT(room, corridor);
  EXPECT_LT(room, plane);
}

// What the log mapping buys: the gap between the room and the degenerate scenes, in s_struct,
// is several times wider than under the default mapping, whose 1/kappa saturates.
TEST(Geometry, LogMappingSeparatesDegenerateScenesMoreWidely) {
  const Hessian6 room = testing::PointToPlaneHessian(testing::ClosedRoom());
  const Hessian6 corridor = testing::PointToPlaneHessian(testing::Corridor());
  const auto gap = [&](ScoreMapping m) {
    return AssessDegeneracy(room, 0.0, WithMapping(m)).s_struct -
           AssessDegeneracy(corridor, 0.0, WithMapping(m)).s_struct;
  };
  EXPECT_GT(gap(ScoreMapping::kLogObservability), 2.0 * gap(ScoreMapping::kObservability));
}

// Scaling H (more points, another residual weight) changes no kappa and no score.
TEST(Geometry, ScoresDoNotDependOnTheScaleOfH) {
  const Hessian6 H = testing::PointToPlaneHessian(testing::ClosedRoom());
  const DegeneracyAssessment a = AssessDegeneracy(H, 0.01);
  const DegeneracyAssessment b = AssessDegeneracy(7.5 * H, 0.01);
  EXPECT_NEAR(a.rotation.kappa, b.rotation.kappa, 1e-9 * a.rotation.kappa);
  EXPECT_NEAR(a.s_deg, b.s_deg, 1e-12);
}

}  // namespace
}  // namespace ealio::degeneracy
