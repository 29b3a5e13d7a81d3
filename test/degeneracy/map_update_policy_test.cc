#include "degeneracy/map_update_policy.h"

#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "degeneracy/degeneracy_error.h"
#include "mapping/voxel_map.h"

namespace ealio::degeneracy {
namespace {

using Action = VoxelVerdict::Action;

// The decider the pipeline hands to mapping::VoxelMap::Insert for one scan.
mapping::VoxelDecider MakeDecider(const MapUpdatePolicy& policy, double s_deg) {
  return [&policy, s_deg](const mapping::Voxel* existing) {
    const VoxelVerdict v = policy.Decide(
        existing != nullptr ? std::optional<double>(existing->confidence) : std::nullopt, s_deg);
    mapping::VoxelDecision d;
    d.action = v.action == Action::kInsert ? mapping::VoxelDecision::Action::kInsert
                                           : mapping::VoxelDecision::Action::kRefuse;
    d.confidence = v.confidence;
    return d;
  };
}

// A small map: the default capacity allocates far more than these tests touch.
mapping::VoxelMapParams SmallMap() {
  mapping::VoxelMapParams p;
  p.capacity = 1000;
  p.num_buckets = 1 << 12;
  return p;
}

// A small patch of floor, every point in one of a few 0.5 m voxels.
std::vector<Eigen::Vector3d> FloorPatch(double z) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) pts.emplace_back(0.05 + 0.12 * i, 0.05 + 0.12 * j, z);
  }
  return pts;
}

struct MapState {
  std::size_t size;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> confidences;
};

MapState Snapshot(const mapping::VoxelMap& map) {
  MapState s{map.size(), map.AllPoints(), {}};
  map.ForEachVoxel([&s](const mapping::Voxel& v) { s.confidences.push_back(v.confidence); });
  return s;
}

TEST(MapUpdatePolicy, FrameGateIsEq16) {
  MapUpdateParams p;
  p.tau_global = 0.6;
  const MapUpdatePolicy policy(p);
  EXPECT_FALSE(policy.FrameAccepted(0.59));
  EXPECT_TRUE(policy.FrameAccepted(0.6));  // s_deg < tau gates; equality passes
  EXPECT_TRUE(policy.FrameAccepted(0.9));
  p.mode = MapUpdateMode::kPlain;
  EXPECT_TRUE(MapUpdatePolicy(p).FrameAccepted(0.01));
}

TEST(MapUpdatePolicy, NewVoxelTakesTheScanScore) {
  const VoxelVerdict v = MapUpdatePolicy().Decide(std::nullopt, 0.83);
  EXPECT_EQ(v.action, Action::kInsert);
  EXPECT_EQ(v.confidence, 0.83);
}

// Eq. (17) with beta = 0.8: q' = 0.8 * 0.7 + 0.2 * 0.9 = 0.74.
TEST(MapUpdatePolicy, UpdateArithmeticIsEq17) {
  MapUpdateParams p;
  p.beta = 0.8;
  p.tau_global = 0.5;
  const VoxelVerdict v = MapUpdatePolicy(p).Decide(0.7, 0.9);
  EXPECT_EQ(v.action, Action::kInsert);
  EXPECT_NEAR(v.confidence, 0.74, 1e-15);
}

TEST(MapUpdatePolicy, LowScoreScanDoesNotDiluteAHighConfidenceVoxel) {
  MapUpdateParams p;
  p.tau_global = 0.6;
  p.protect_confidence = 0.8;
  p.protect_margin = 0.1;
  const MapUpdatePolicy policy(p);
  const VoxelVerdict refused = policy.Decide(0.95, 0.7);  // 0.25 below a protected voxel
  EXPECT_EQ(refused.action, Action::kRefuse);
  EXPECT_EQ(refused.confidence, 0.95);
  EXPECT_EQ(policy.Decide(0.95, 0.9).action, Action::kInsert);   // within the margin
  EXPECT_EQ(policy.Decide(0.75, 0.62).action, Action::kInsert);  // voxel not protected
  p.mode = MapUpdateMode::kPlain;
  EXPECT_EQ(MapUpdatePolicy(p).Decide(0.95, 0.7).action, Action::kInsert);
}

// The paper's policy (the default is kUnmapped, test/degeneracy/gate_policy_test.cc).
MapUpdateParams PaperPolicy() {
  MapUpdateParams p;
  p.policy = GatePolicy::kPaper;
  return p;
}

TEST(MapUpdatePolicy, GatedScanIsRefusedEverywhere) {
  const MapUpdatePolicy policy(PaperPolicy());
  EXPECT_EQ(policy.Decide(std::nullopt, 0.5).action, Action::kRefuse);
  EXPECT_EQ(policy.Decide(0.3, 0.5).action, Action::kRefuse);
  EXPECT_EQ(policy.Decide(0.3, 0.5).confidence, 0.3);
}

TEST(MapUpdatePolicy, RejectsOutOfRangeInput) {
  const MapUpdatePolicy policy;
  EXPECT_THROW(policy.FrameAccepted(1.2), DegeneracyError);
  EXPECT_THROW(policy.FrameAccepted(std::nan("")), DegeneracyError);
  EXPECT_THROW(policy.Decide(-0.1, 0.8), DegeneracyError);
  MapUpdateParams p;
  p.beta = 1.5;
  EXPECT_THROW(MapUpdatePolicy{p}, DegeneracyError);
  p = {};
  p.tau_global = -0.2;
  EXPECT_THROW(MapUpdatePolicy{p}, DegeneracyError);
}

// With the real voxel map: a scan below tau_global changes nothing, whether the pipeline skips
// Insert on FrameAccepted or passes the decider anyway.
TEST(MapUpdatePolicyWithVoxelMap, GatedScanLeavesTheMapUnchanged) {
  const MapUpdatePolicy policy(PaperPolicy());
  mapping::VoxelMap map(SmallMap());
  map.Insert(FloorPatch(0.1), MakeDecider(policy, 0.9));
  const MapState before = Snapshot(map);
  ASSERT_GT(before.size, 0u);
  const double s_low = 0.55;
  ASSERT_FALSE(policy.FrameAccepted(s_low));
  std::vector<Eigen::Vector3d> scan = FloorPatch(0.12);
  for (const Eigen::Vector3d& p : FloorPatch(3.1)) scan.push_back(p);  // new voxels too
  const mapping::InsertStats stats = map.Insert(scan, MakeDecider(policy, s_low));
  EXPECT_EQ(stats.points_added, 0);
  EXPECT_EQ(stats.created + stats.replaced + stats.updated, 0);
  const MapState after = Snapshot(map);
  EXPECT_EQ(after.size, before.size);
  EXPECT_EQ(after.points, before.points);
  EXPECT_EQ(after.confidences, before.confidences);
}

TEST(MapUpdatePolicyWithVoxelMap, ConfidenceFollowsEq17AndProtection) {
  MapUpdateParams p;
  p.beta = 0.5;
  p.tau_global = 0.6;
  p.protect_confidence = 0.8;
  p.protect_margin = 0.1;
  const MapUpdatePolicy policy(p);
  mapping::VoxelMapParams mp = SmallMap();
  mp.max_points_per_voxel = 1000;
  mapping::VoxelMap map(mp);
  const Eigen::Vector3d probe(0.2, 0.2, 0.1);
  map.Insert({probe}, MakeDecider(policy, 0.9));
  EXPECT_EQ(map.FindPoint(probe)->confidence, 0.9);
  map.Insert({probe + Eigen::Vector3d(0.01, 0, 0)}, MakeDecider(policy, 0.84));
  EXPECT_NEAR(map.FindPoint(probe)->confidence, 0.87, 1e-15);  // 0.5 * 0.9 + 0.5 * 0.84
  const int points = map.FindPoint(probe)->num_points;
  const mapping::InsertStats refused =
      map.Insert({probe + Eigen::Vector3d(0.02, 0, 0)}, MakeDecider(policy, 0.65));
  EXPECT_EQ(refused.refused, 1);
  EXPECT_EQ(map.FindPoint(probe)->num_points, points);
  EXPECT_NEAR(map.FindPoint(probe)->confidence, 0.87, 1e-15);
}

// One bucket: every voxel of another key collides and replaces the old one, with q = s_deg.
TEST(MapUpdatePolicyWithVoxelMap, CollisionReplacementStartsAtTheScanScore) {
  const MapUpdatePolicy policy;
  mapping::VoxelMapParams mp = SmallMap();
  mp.num_buckets = 1;
  mapping::VoxelMap map(mp);
  map.Insert({Eigen::Vector3d(0.1, 0.1, 0.1)}, MakeDecider(policy, 0.95));
  const Eigen::Vector3d far(5.1, 5.1, 0.1);
  const mapping::InsertStats stats = map.Insert({far}, MakeDecider(policy, 0.7));
  EXPECT_EQ(stats.replaced, 1);
  ASSERT_NE(map.FindPoint(far), nullptr);
  EXPECT_EQ(map.FindPoint(far)->confidence, 0.7);
  EXPECT_EQ(map.FindPoint(Eigen::Vector3d(0.1, 0.1, 0.1)), nullptr);
}

TEST(RecommendedMapUpdateParams, KeepTheProtectionAboveTheGate) {
  for (ScoreMapping m : {ScoreMapping::kObservability, ScoreMapping::kLogObservability}) {
    const MapUpdateParams p = RecommendedMapUpdateParams(m);
    EXPECT_GT(p.protect_confidence, p.tau_global);
    EXPECT_NO_THROW(MapUpdatePolicy{p});
  }
  // The printed eq. (11) leaves the gate open: it never refuses.
  const MapUpdatePolicy literal(RecommendedMapUpdateParams(ScoreMapping::kLiteral));
  EXPECT_TRUE(literal.FrameAccepted(0.0));
  EXPECT_EQ(literal.Decide(1.0, 0.0).action, Action::kInsert);
}

}  // namespace
}  // namespace ealio::degeneracy
