// The per-point insertion stamps of the voxel map.
#include <vector>

#include <gtest/gtest.h>

#include "mapping/voxel_map.h"

namespace ealio::mapping {
namespace {

using Eigen::Vector3d;

VoxelMapParams Small() {
  VoxelMapParams p;
  p.capacity = 64;
  p.num_buckets = 4096;
  p.max_points_per_voxel = 4;
  p.min_points_for_covariance = 3;
  return p;
}

// The stamps of the points of the voxel holding `p`, in storage order.
std::vector<std::uint32_t> StampsAt(const VoxelMap& map, const Vector3d& p) {
  const Voxel* v = map.FindPoint(p);
  if (!v) return {};
  return std::vector<std::uint32_t>(v->stamps, v->stamps + v->num_points);
}

TEST(VoxelStamps, EachPointCarriesTheCallThatAddedIt) {
  VoxelMap map(Small());
  EXPECT_EQ(map.stamps(), 0u);
  const Vector3d a(0.1, 0.1, 0.1), b(3.1, 0.1, 0.1);
  map.Insert({a, a + Vector3d(0.01, 0, 0)});
  map.Insert({a + Vector3d(0.02, 0, 0), b});
  EXPECT_EQ(map.stamps(), 2u);
  EXPECT_EQ(StampsAt(map, a), (std::vector<std::uint32_t>{1, 1, 2}));
  EXPECT_EQ(StampsAt(map, b), (std::vector<std::uint32_t>{2}));
  // A full voxel takes no more points and keeps its stamps; the call still counts.
  map.Insert({a, a, a});
  EXPECT_EQ(map.stamps(), 3u);
  EXPECT_EQ(StampsAt(map, a), (std::vector<std::uint32_t>{1, 1, 2, 3}));
}

TEST(VoxelStamps, CallsWithoutPointsDoNotCountAndClearKeepsCounting) {
  VoxelMap map(Small());
  map.Insert({});
  map.Insert({Vector3d(std::nan(""), 0, 0)});
  EXPECT_EQ(map.stamps(), 0u);
  // A call whose every voxel is refused touched the map's voxels and counts.
  map.Insert({Vector3d(0.1, 0.1, 0.1)}, [](const Voxel*) {
    return VoxelDecision{VoxelDecision::Action::kRefuse, 1.0};
  });
  EXPECT_EQ(map.stamps(), 1u);
  map.Clear();
  map.Insert({Vector3d(0.1, 0.1, 0.1)});
  EXPECT_EQ(StampsAt(map, Vector3d(0.1, 0.1, 0.1)), (std::vector<std::uint32_t>{2}));
}

TEST(VoxelStamps, AReplacedVoxelStartsWithTheNewStamps) {
  VoxelMapParams p = Small();
  p.num_buckets = 1;  // every new key collides
  VoxelMap map(p);
  map.Insert({Vector3d(0.1, 0.1, 0.1)});
  map.Insert({Vector3d(5.1, 0.1, 0.1), Vector3d(5.2, 0.1, 0.1)});
  EXPECT_TRUE(StampsAt(map, Vector3d(0.1, 0.1, 0.1)).empty());
  EXPECT_EQ(StampsAt(map, Vector3d(5.1, 0.1, 0.1)), (std::vector<std::uint32_t>{2, 2}));
}

}  // namespace
}  // namespace ealio::mapping
