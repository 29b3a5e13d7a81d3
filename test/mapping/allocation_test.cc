// The query paths (map lookup, GICP target, plane fit, k nearest, one multi-radius normal)
// must not touch the heap: they run for every point in every solver iteration. The global
// allocation functions of this test binary are replaced by counting ones to check it.
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "mapping/correspondence.h"
#include "mapping/normals.h"
#include "mapping/point_grid.h"
#include "mapping/voxel_map.h"
#include "test/mapping/scenes.h"

// GCC's -Wmismatched-new-delete takes the free() in the replaced operator delete, once
// inlined, for a mismatch with the new-expression it frees; the pairing is correct here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace ealio::mapping {
namespace {

using Eigen::Vector3d;

TEST(AllocationTest, QueriesDoNotAllocate) {
  VoxelMapParams mp;
  mp.capacity = 20000;
  mp.num_buckets = 1 << 16;
  VoxelMap map(mp);
  const std::vector<Vector3d> room = test::RoomPoints(Vector3d(6, 5, 3), 100.0, 1);
  map.Insert(room);
  const CorrespondenceSearch search(map, CorrespondenceParams());
  const MultiRadiusNormalEstimator normals;
  const PointGrid grid(room, normals.max_radius());
  std::vector<Vector3d> queries = test::RoomPoints(Vector3d(6, 5, 3), 2.0, 2);
  ASSERT_GT(queries.size(), 50u);

  // The counter sees allocations at all (the replacement is in effect).
  const long probe = g_allocations.load();
  auto* v = new std::vector<double>(16);
  v->at(3) = 1.0;
  delete v;
  ASSERT_GE(g_allocations.load() - probe, 2);

  int planes = 0, gicp = 0, stable = 0, misses = 0;
  const long before = g_allocations.load();
  for (const Vector3d& q : queries) {
    PlaneTarget plane;
    GicpTarget target;
    std::array<Vector3d, kMaxPlaneNeighbors> pts;
    std::array<double, kMaxPlaneNeighbors> d2;
    planes += search.FindPlane(q, Vector3d(3, 2.5, 1.5), &plane);
    gicp += search.FindGicpTarget(q, &target);
    search.FindNearest(q, 8, 0.5, &pts, &d2);
    stable += normals.ComputeOne(q, grid, Vector3d(3, 2.5, 1.5)).is_stable_plane;
    if (map.FindPoint(q) == nullptr) ++misses;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(planes, 0);  // the queries did real work
  EXPECT_GT(gicp, 0);
  EXPECT_GT(stable, 0);
  EXPECT_LT(misses, static_cast<int>(queries.size()));
}

}  // namespace
}  // namespace ealio::mapping
