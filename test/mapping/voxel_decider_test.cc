// The caller-controlled insertion of VoxelMap: the hook the degeneracy-aware update of the
// paper's Sec. III-C is built on.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "mapping/mapping_error.h"
#include "mapping/voxel_map.h"
#include "test/mapping/scenes.h"

namespace ealio::mapping {
namespace {

using Eigen::Vector3d;
using Action = VoxelDecision::Action;

VoxelMapParams Params(int buckets = 1 << 12) {
  VoxelMapParams p;
  p.capacity = 512;
  p.num_buckets = buckets;
  return p;
}

struct Snapshot {
  std::vector<VoxelKey> keys;
  std::vector<int> counts;
  std::vector<double> confidence;
  std::vector<std::uint64_t> stamps;
  std::vector<Vector3d> points;
  bool operator==(const Snapshot& o) const {
    return keys == o.keys && counts == o.counts && confidence == o.confidence &&
           stamps == o.stamps && points == o.points;
  }
};

Snapshot Take(const VoxelMap& map) {
  Snapshot s;
  map.ForEachVoxel([&s](const Voxel& v) {
    s.keys.push_back(v.key);
    s.counts.push_back(v.num_points);
    s.confidence.push_back(v.confidence);
    s.stamps.push_back(v.last_used);
  });
  s.points = map.AllPoints();
  return s;
}

TEST(VoxelDeciderTest, RefuseChangesNothing) {
  VoxelMap map(Params());
  map.Insert(test::RoomPoints(Vector3d(2, 2, 2), 5.0, 1));
  const Snapshot before = Take(map);
  // The same voxels again plus new ones far away: all refused.
  std::vector<Vector3d> more = test::RoomPoints(Vector3d(2, 2, 2), 5.0, 2);
  more.push_back(Vector3d(50.0, 50.0, 50.0));
  const InsertStats s = map.Insert(more, [](const Voxel*) {
    return VoxelDecision{Action::kRefuse, 0.0};
  });
  EXPECT_GT(s.refused, 1);
  EXPECT_EQ(s.created + s.updated + s.replaced + s.points_added, 0);
  EXPECT_TRUE(Take(map) == before);
}

TEST(VoxelDeciderTest, StoresTheDecidedConfidence) {
  VoxelMap map(Params());
  const Vector3d p(0.1, 0.1, 0.1);
  map.Insert({p}, [](const Voxel* existing) {
    EXPECT_EQ(existing, nullptr);
    return VoxelDecision{Action::kInsert, 0.3};  // q_v = s_deg at creation
  });
  ASSERT_NE(map.FindPoint(p), nullptr);
  EXPECT_DOUBLE_EQ(map.FindPoint(p)->confidence, 0.3);
  // q_v <- beta q_v + (1 - beta) s_deg, Eq. (14), with beta = 0.5, s_deg = 0.9.
  map.Insert({p}, [](const Voxel* existing) {
    EXPECT_NE(existing, nullptr);
    return VoxelDecision{Action::kInsert, 0.5 * existing->confidence + 0.5 * 0.9};
  });
  EXPECT_DOUBLE_EQ(map.FindPoint(p)->confidence, 0.6);
  EXPECT_EQ(map.FindPoint(p)->num_points, 2);
  // The plain update leaves the stored confidence alone.
  map.Insert({p});
  EXPECT_DOUBLE_EQ(map.FindPoint(p)->confidence, 0.6);
}

TEST(VoxelDeciderTest, AskedOncePerVoxelPerCall) {
  VoxelMap map(Params());
  std::vector<Vector3d> pts;
  for (int i = 0; i < 10; ++i) {  // three voxels, interleaved
    pts.push_back(Vector3d(0.1 + 0.01 * i, 0.1, 0.1));
    pts.push_back(Vector3d(1.1, 0.1 + 0.01 * i, 0.1));
    pts.push_back(Vector3d(2.1, 0.1, 0.1 + 0.01 * i));
  }
  int calls = 0, with_existing = 0;
  auto decide = [&](const Voxel* existing) {
    ++calls;
    if (existing != nullptr) ++with_existing;
    return VoxelDecision{Action::kInsert, 0.7};
  };
  InsertStats s = map.Insert(pts, decide);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(with_existing, 0);
  EXPECT_EQ(s.created, 3);
  EXPECT_EQ(s.points_added, 30);
  calls = 0;
  s = map.Insert(pts, decide);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(with_existing, 3);
  EXPECT_EQ(s.updated, 3);
}

TEST(VoxelDeciderTest, DeciderSeesTheVoxelThePointsFallIn) {
  VoxelMap map(Params());
  map.Insert({Vector3d(0.1, 0.1, 0.1), Vector3d(3.1, 0.1, 0.1)});
  std::vector<VoxelKey> seen;
  map.Insert({Vector3d(3.2, 0.2, 0.2)}, [&seen](const Voxel* existing) {
    if (existing) seen.push_back(existing->key);
    return VoxelDecision{Action::kInsert, 1.0};
  });
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0], (VoxelKey{6, 0, 0}));
}

TEST(VoxelDeciderTest, RefusedCollisionKeepsTheOldVoxel) {
  VoxelMap map(Params(/*buckets=*/1));
  map.Insert({Vector3d(0.1, 0.1, 0.1)});
  const InsertStats s = map.Insert({Vector3d(5.1, 0.1, 0.1)}, [](const Voxel* existing) {
    EXPECT_EQ(existing, nullptr);  // a voxel would be created (replacing the other)
    return VoxelDecision{Action::kRefuse, 0.0};
  });
  EXPECT_EQ(s.refused, 1);
  EXPECT_EQ(s.replaced, 0);
  EXPECT_NE(map.Find({0, 0, 0}), nullptr);
  const InsertStats s2 = map.Insert({Vector3d(5.1, 0.1, 0.1)}, [](const Voxel*) {
    return VoxelDecision{Action::kInsert, 0.4};
  });
  EXPECT_EQ(s2.replaced, 1);
  EXPECT_EQ(map.Find({0, 0, 0}), nullptr);
  EXPECT_DOUBLE_EQ(map.Find({10, 0, 0})->confidence, 0.4);
}

TEST(VoxelDeciderTest, NonFiniteConfidenceIsRejected) {
  VoxelMap map(Params());
  auto nan_decider = [](const Voxel*) {
    return VoxelDecision{Action::kInsert, std::numeric_limits<double>::quiet_NaN()};
  };
  EXPECT_THROW(map.Insert({Vector3d(0.1, 0.1, 0.1)}, nan_decider), MappingError);
  EXPECT_EQ(map.size(), 0u);
  EXPECT_THROW(map.Insert({Vector3d(0.1, 0.1, 0.1)}, VoxelDecider()), MappingError);
}

TEST(VoxelDeciderTest, FullVoxelIsStillAskedAndKeepsItsPoints) {
  VoxelMap map(Params());
  std::vector<Vector3d> pts;
  for (int i = 0; i < 25; ++i) pts.push_back(Vector3d(0.01 * (i + 1), 0.2, 0.3));
  map.Insert(pts);
  const Voxel* v = map.Find({0, 0, 0});
  ASSERT_NE(v, nullptr);
  ASSERT_TRUE(v->full());
  const Vector3d mean = v->mean;
  bool saw_full = false;
  const InsertStats s = map.Insert({Vector3d(0.4, 0.4, 0.4)}, [&saw_full](const Voxel* e) {
    saw_full = e != nullptr && e->full();
    return VoxelDecision{Action::kInsert, 0.25};
  });
  EXPECT_TRUE(saw_full);
  EXPECT_EQ(s.points_capped, 1);
  EXPECT_EQ(s.points_added, 0);
  EXPECT_EQ(v->mean, mean);
  EXPECT_DOUBLE_EQ(v->confidence, 0.25);
  EXPECT_EQ(v->last_used, 2u);
}

}  // namespace
}  // namespace ealio::mapping
