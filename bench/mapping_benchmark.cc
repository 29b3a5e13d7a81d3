// Micro-benchmarks of mapping/: correspondence queries, map insertion, and the per-scan
// downsampling + multi-radius normals, on a synthetic Avia-like scan of a street-like scene.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "mapping/correspondence.h"
#include "mapping/normals.h"
#include "mapping/preprocess.h"
#include "mapping/voxel_map.h"

namespace ealio::mapping {
namespace {

using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

// n rays in a 70 x 77 degree field of view (Livox Avia) cast from the origin at a scene of
// ground (z = -1.5), two side walls (y = +-8), an end wall (x = 40) and poles, 2 cm noise.
std::vector<Vector3d> SyntheticScan(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> az(-35.2 * kPi / 180, 35.2 * kPi / 180);
  std::uniform_real_distribution<double> el(-38.6 * kPi / 180, 38.6 * kPi / 180);
  std::normal_distribution<double> noise(0.0, 0.02);
  const double poles[][2] = {{8.0, 3.0}, {14.0, -4.0}, {22.0, 2.5}, {30.0, -1.0}};
  std::vector<Vector3d> pts;
  pts.reserve(n);
  while (static_cast<int>(pts.size()) < n) {
    const double a = az(rng), e = el(rng);
    const Vector3d d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    double t = 40.0 / d.x();
    if (d.z() < 0) t = std::min(t, -1.5 / d.z());
    if (d.y() != 0) t = std::min(t, 8.0 / std::abs(d.y()));
    for (const auto& c : poles) {  // vertical cylinders of radius 0.3
      const double b = d.x() * c[0] + d.y() * c[1];
      const double dd = d.head<2>().squaredNorm();
      const double disc = b * b - dd * (c[0] * c[0] + c[1] * c[1] - 0.09);
      if (disc >= 0) t = std::min(t, (b - std::sqrt(disc)) / dd);
    }
    const Vector3d p = t * d;
    if (p.z() > 4.0) continue;  // open sky: no return
    pts.push_back(p + noise(rng) * d);
  }
  return pts;
}

// A map built from 10 scans along x, and queries near its surfaces.
struct MapFixture {
  VoxelMap map;
  std::vector<Vector3d> queries;
  MapFixture() : map(VoxelMapParams()) {
    for (int s = 0; s < 10; ++s) {
      std::vector<Vector3d> scan = SyntheticScan(24000, 100 + s);
      for (Vector3d& p : scan) p.x() += 0.5 * s;
      map.Insert(Preprocess(scan).points);
    }
    std::vector<Vector3d> scan = SyntheticScan(24000, 7);
    std::mt19937 rng(8);
    std::normal_distribution<double> jitter(0.0, 0.01);
    for (const Vector3d& p : Preprocess(scan).points) {
      queries.push_back(p + Vector3d(jitter(rng), jitter(rng), jitter(rng)));
    }
  }
};

MapFixture& Fixture() {
  static MapFixture f;
  return f;
}

void BM_GicpTarget(benchmark::State& state) {
  MapFixture& f = Fixture();
  CorrespondenceParams params;
  params.gicp_rule = state.range(0) ? GicpTargetRule::kNearestMean : GicpTargetRule::kFirstValid;
  const CorrespondenceSearch search(f.map, params);
  std::size_t i = 0;
  int found = 0;
  for (auto _ : state) {
    GicpTarget t;
    found += search.FindGicpTarget(f.queries[i], &t);
    benchmark::DoNotOptimize(t);
    if (++i == f.queries.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["found"] = static_cast<double>(found) / state.iterations();
  // Match quality, outside the timing: mean distance of the query to the target voxel's
  // plane (the queries are scan points, so a good target has them on its plane).
  double sum = 0.0;
  int n = 0;
  for (const Vector3d& q : f.queries) {
    GicpTarget t;
    if (!search.FindGicpTarget(q, &t)) continue;
    sum += std::abs(t.voxel->normal.dot(q - t.mean));
    ++n;
  }
  state.counters["plane_dist_mm"] = 1e3 * sum / std::max(n, 1);
}
BENCHMARK(BM_GicpTarget)->Arg(0)->Arg(1)->ArgName("nearest_mean");

void BM_PlaneTarget(benchmark::State& state) {
  MapFixture& f = Fixture();
  const CorrespondenceSearch search(f.map, CorrespondenceParams());
  std::size_t i = 0;
  int found = 0;
  for (auto _ : state) {
    PlaneTarget t;
    found += search.FindPlane(f.queries[i], Vector3d::Zero(), &t);
    benchmark::DoNotOptimize(t);
    if (++i == f.queries.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["found"] = static_cast<double>(found) / state.iterations();
}
BENCHMARK(BM_PlaneTarget);

// Inserting downsampled scans while driving along x (new voxels every scan, so creation,
// updates and, once full, eviction are all exercised). Items are points.
void BM_MapInsert(benchmark::State& state) {
  VoxelMapParams params;
  params.capacity = static_cast<int>(state.range(0));
  VoxelMap map(params);
  std::vector<std::vector<Vector3d>> scans;
  for (int s = 0; s < 20; ++s) scans.push_back(Preprocess(SyntheticScan(24000, s)).points);
  std::size_t points = 0;
  int s = 0;
  for (auto _ : state) {
    std::vector<Vector3d> scan = scans[s % scans.size()];
    for (Vector3d& p : scan) p.x() += 2.0 * s;
    const InsertStats st = map.Insert(scan);
    benchmark::DoNotOptimize(st);
    points += scan.size();
    ++s;
  }
  state.SetItemsProcessed(static_cast<int64_t>(points));
  state.counters["voxels"] = static_cast<double>(map.size());
  state.counters["MB"] = map.MemoryBytes() / 1e6;
}
BENCHMARK(BM_MapInsert)
    ->Arg(20000)
    ->Arg(200000)
    ->ArgName("capacity")
    ->Unit(benchmark::kMillisecond);

void BM_Preprocess(benchmark::State& state) {
  const std::vector<Vector3d> scan = SyntheticScan(24000, 1);
  for (auto _ : state) benchmark::DoNotOptimize(Preprocess(scan));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(scan.size()));
}
BENCHMARK(BM_Preprocess)->Unit(benchmark::kMillisecond);

// Normals alone, at the downsampled points from the filtered cloud. Items are queries.
void BM_Normals(benchmark::State& state) {
  const PreprocessedScan pre = Preprocess(SyntheticScan(24000, 1));
  const MultiRadiusNormalEstimator normals;
  for (auto _ : state) benchmark::DoNotOptimize(normals.Compute(pre.points, pre.filtered));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(pre.points.size()));
}
BENCHMARK(BM_Normals)->Unit(benchmark::kMillisecond);

void BM_PreprocessAndNormals(benchmark::State& state) {
  const std::vector<Vector3d> scan = SyntheticScan(24000, 1);
  const MultiRadiusNormalEstimator normals;
  std::size_t stable = 0, total = 0;
  for (auto _ : state) {
    const PreprocessedScan pre = Preprocess(scan);
    const std::vector<MultiRadiusNormal> n = normals.Compute(pre.points, pre.filtered);
    for (const MultiRadiusNormal& m : n) stable += m.is_stable_plane;
    total += n.size();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(scan.size()));
  state.counters["downsampled"] = static_cast<double>(total) / state.iterations();
  state.counters["stable_frac"] = static_cast<double>(stable) / std::max<std::size_t>(total, 1);
}
BENCHMARK(BM_PreprocessAndNormals)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ealio::mapping
