// The gate policies beside the paper's (degeneracy/map_update_policy.h: kUncertainty,
// kDirectionAware, kUnmapped) and the pose uncertainty they read (degeneracy/degeneracy_score.h).
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "degeneracy/degeneracy_error.h"
#include "degeneracy/degeneracy_score.h"
#include "degeneracy/map_update_policy.h"

namespace ealio::degeneracy {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// A diagonal H: translation information (m^-2) then rotation (rad^-2).
Matrix6d Diagonal(const Eigen::Vector3d& translation, const Eigen::Vector3d& rotation) {
  Eigen::Matrix<double, 6, 1> d;
  d << translation, rotation;
  return d.asDiagonal();
}

TEST(PoseUncertainty, IsTheWorstStandardDeviationOfHInverse) {
  double st = 0.0, sr = 0.0;
  PoseUncertainty(Diagonal({400.0, 1.0e4, 1.0e4}, {2.5e3, 1.0e4, 1.0e4}), 1e-6, &st, &sr);
  EXPECT_NEAR(st, 0.05, 1e-12);  // 1 / sqrt(400)
  EXPECT_NEAR(sr, 0.02, 1e-12);  // 1 / sqrt(2500)
  PoseUncertainty(Diagonal({0.0, 1.0e4, 1.0e4}, {1.0, 1.0, 1.0}), 1e-6, &st, &sr);
  EXPECT_TRUE(std::isinf(st));
  EXPECT_TRUE(std::isinf(sr));
}

TEST(PoseUncertainty, CouplingRaisesTheMarginalError) {
  // Translation x and rotation z share information (a lever arm): the marginal error of x is
  // larger than 1 / sqrt(H_xx).
  Matrix6d H = Diagonal({100.0, 100.0, 100.0}, {100.0, 100.0, 100.0});
  H(0, 5) = H(5, 0) = 90.0;
  double st = 0.0, sr = 0.0;
  PoseUncertainty(H, 1e-6, &st, &sr);
  EXPECT_GT(st, 0.1 * 2.0);  // 1 / sqrt(100 - 81) = 0.229
  EXPECT_NEAR(st, 1.0 / std::sqrt(100.0 - 81.0), 1e-9);
}

DegeneracyAssessment Assessed(const Matrix6d& H) {
  return AssessDegeneracy(H, std::nullopt, DegeneracyParams{});
}

MapUpdateParams Policy(GatePolicy policy) {
  MapUpdateParams p;
  p.policy = policy;
  return p;
}

TEST(GatePolicy, UncertaintyGatesOnMetresNotOnRatios) {
  const MapUpdatePolicy policy(Policy(GatePolicy::kUncertainty));
  // kappa_t = 1e6 but every direction within 3.2 cm: well observed with one weaker axis.
  const DegeneracyAssessment tight = Assessed(Diagonal({1.0e3, 1.0e9, 1.0e9}, {1e6, 1e6, 1e6}));
  EXPECT_GT(tight.translation.kappa, 100.0);
  EXPECT_TRUE(policy.FrameAccepted(tight));
  EXPECT_FALSE(MapUpdatePolicy(Policy(GatePolicy::kPaper)).FrameAccepted(tight));
  // kappa_t = 4 but 10 cm along x: 0.1 m > 0.1 * 0.5 m.
  const DegeneracyAssessment loose = Assessed(Diagonal({100.0, 400.0, 400.0}, {1e6, 1e6, 1e6}));
  EXPECT_FALSE(policy.FrameAccepted(loose));
  // A rotation error counts at the lever: 0.01 rad at 10 m is 0.1 m.
  const DegeneracyAssessment turned = Assessed(Diagonal({1e8, 1e8, 1e8}, {1e4, 1e8, 1e8}));
  EXPECT_FALSE(policy.FrameAccepted(turned));
}

TEST(GatePolicy, DirectionAwareAdmitsEveryScanButOnlyIndependentPoints) {
  const MapUpdatePolicy policy(Policy(GatePolicy::kDirectionAware));
  // A tunnel along x.
  const DegeneracyAssessment tunnel = Assessed(Diagonal({1.0, 1e4, 1e4}, {1e4, 1e4, 1e4}));
  EXPECT_TRUE(policy.FrameAccepted(tunnel));
  const std::vector<Eigen::Vector3d> weak = policy.WeakDirections(tunnel);
  ASSERT_EQ(weak.size(), 1u);
  EXPECT_NEAR(std::abs(weak[0].x()), 1.0, 1e-9);
  // Wall (normal y) and floor (normal z) points enter; a portal point (normal x), a point at
  // 45 degrees and one without a normal are withheld.
  const std::vector<Eigen::Vector3d> normals = {
      Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
      Eigen::Vector3d(1, 1, 0).normalized(), Eigen::Vector3d::UnitY()};
  const std::vector<std::uint8_t> has_normal = {1, 1, 1, 1, 0};
  const std::vector<std::uint8_t> ok = policy.InsertablePoints(normals, has_normal, weak);
  EXPECT_EQ(ok, (std::vector<std::uint8_t>{1, 1, 0, 0, 0}));
  // A well-conditioned scan: no weak direction, every point enters.
  const DegeneracyAssessment room = Assessed(Diagonal({1e4, 1e4, 1e4}, {1e4, 1e4, 1e4}));
  EXPECT_TRUE(policy.WeakDirections(room).empty());
  EXPECT_EQ(policy.InsertablePoints(normals, has_normal, {}), (std::vector<std::uint8_t>(5, 1)));
}

TEST(GatePolicy, OnlyTheDirectionAwarePolicyNamesWeakDirections) {
  const DegeneracyAssessment tunnel = Assessed(Diagonal({1.0, 1e4, 1e4}, {1e4, 1e4, 1e4}));
  EXPECT_TRUE(MapUpdatePolicy(Policy(GatePolicy::kPaper)).WeakDirections(tunnel).empty());
  MapUpdateParams plain = Policy(GatePolicy::kDirectionAware);
  plain.mode = MapUpdateMode::kPlain;
  EXPECT_TRUE(MapUpdatePolicy(plain).WeakDirections(tunnel).empty());
  EXPECT_TRUE(MapUpdatePolicy(plain).FrameAccepted(tunnel));
}

TEST(GatePolicy, DecideDoesNotGateUnderTheOtherPolicies) {
  // s_deg below tau: refused under the paper's policy, voxel confidence kept otherwise.
  const MapUpdatePolicy paper(Policy(GatePolicy::kPaper));
  const MapUpdatePolicy direction(Policy(GatePolicy::kDirectionAware));
  EXPECT_EQ(paper.Decide(std::nullopt, 0.3).action, VoxelVerdict::Action::kRefuse);
  const VoxelVerdict v = direction.Decide(std::nullopt, 0.3);
  EXPECT_EQ(v.action, VoxelVerdict::Action::kInsert);
  EXPECT_DOUBLE_EQ(v.confidence, 0.3);
}

TEST(GatePolicy, UnmappedLetsAGatedScanCreateVoxelsButTouchNoExistingOne) {
  const MapUpdatePolicy unmapped(Policy(GatePolicy::kUnmapped));
  EXPECT_TRUE(unmapped.GatedScansFillUnmapped());
  EXPECT_FALSE(MapUpdatePolicy(Policy(GatePolicy::kPaper)).GatedScansFillUnmapped());
  // The frame verdict is the paper's, so the scan is still reported as gated.
  const DegeneracyAssessment tunnel = Assessed(Diagonal({1.0, 1e4, 1e4}, {1e4, 1e4, 1e4}));
  EXPECT_EQ(unmapped.FrameAccepted(tunnel),
            MapUpdatePolicy(Policy(GatePolicy::kPaper)).FrameAccepted(tunnel));
  EXPECT_FALSE(unmapped.FrameAccepted(0.3));
  // Gated (0.3 < tau): a new voxel enters at q_v = s_deg; an existing one, however weak, keeps
  // its points and its confidence.
  const VoxelVerdict created = unmapped.Decide(std::nullopt, 0.3);
  EXPECT_EQ(created.action, VoxelVerdict::Action::kInsert);
  EXPECT_DOUBLE_EQ(created.confidence, 0.3);
  const VoxelVerdict kept = unmapped.Decide(0.2, 0.3);
  EXPECT_EQ(kept.action, VoxelVerdict::Action::kRefuse);
  EXPECT_DOUBLE_EQ(kept.confidence, 0.2);
  // Accepted: eq. (17) as under the paper's policy.
  const VoxelVerdict paper = MapUpdatePolicy(Policy(GatePolicy::kPaper)).Decide(0.6, 0.9);
  const VoxelVerdict same = unmapped.Decide(0.6, 0.9);
  EXPECT_EQ(same.action, paper.action);
  EXPECT_DOUBLE_EQ(same.confidence, paper.confidence);
  // In plain mode nothing is gated and nothing fills: every scan enters whole.
  MapUpdateParams plain = Policy(GatePolicy::kUnmapped);
  plain.mode = MapUpdateMode::kPlain;
  EXPECT_FALSE(MapUpdatePolicy(plain).GatedScansFillUnmapped());
  EXPECT_EQ(MapUpdatePolicy(plain).Decide(0.2, 0.3).action, VoxelVerdict::Action::kInsert);
}

TEST(GatePolicy, RejectsBadParameters) {
  MapUpdateParams p = Policy(GatePolicy::kUncertainty);
  p.uncertainty_fraction = 0.0;
  EXPECT_THROW(MapUpdatePolicy{p}, DegeneracyError);
  p = Policy(GatePolicy::kDirectionAware);
  p.direction_max_condition = 1.0;
  EXPECT_THROW(MapUpdatePolicy{p}, DegeneracyError);
  p = Policy(GatePolicy::kDirectionAware);
  p.direction_max_normal_cos = 1.5;
  EXPECT_THROW(MapUpdatePolicy{p}, DegeneracyError);
}

}  // namespace
}  // namespace ealio::degeneracy
