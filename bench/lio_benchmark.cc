// The per-scan stages of the odometry on simulated Avia frames of the two densest scenes of
// the suite (garden, trail), with the shipped sim_avia.yaml parameters:
//   ealio_lio_benchmark --benchmark_filter=Prepare
// BM_Prepare* time ScanPreparation (downsampling with VSCE, the normals' cloud, the normals;
// BM_Prepare on 1 and 2 threads: `taskset -c 0,1` to give it both),
// BM_PlaneSearch and BM_GicpSearch the correspondence searches of one scan against a map of
// the ten scans before it (placed with the ground truth), as the association runs them.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/parallel.h"
#include "lio/config.h"
#include "lio/scan_preparation.h"
#include "mapping/correspondence.h"
#include "mapping/preprocess.h"
#include "mapping/voxel_map.h"
#include "sim/lidar_simulator.h"
#include "sim/scene_loader.h"
#include "sim/trajectory.h"

namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr std::int64_t kFirstFrame = 100;  // 10 s in: driving, past the static start
constexpr int kMapFrames = 10;

const ealio::lio::OdometryParams& Params() {
  static const ealio::lio::OdometryParams params =
      ealio::lio::LoadConfig(ealio::sim::DefaultConfigDir() + "/sim_avia.yaml").odometry;
  return params;
}

// Frames kFirstFrame .. kFirstFrame + kMapFrames of a scene: the points in the LiDAR frame,
// and in the world frame through each point's true pose (no distortion left).
struct SceneFrames {
  std::vector<std::vector<Vector3d>> lidar;
  std::vector<std::vector<Vector3d>> world;
  std::vector<Isometry3d> end_pose;  // world from LiDAR at each frame's end
};

// The suite's trajectory through each scene.
const std::map<std::string, std::string> kTrajectory = {{"garden", "loop"}, {"trail", "trail"}};

SceneFrames MakeFrames(const std::string& name) {
  const std::string dir = ealio::sim::DefaultConfigDir();
  const ealio::sim::SceneSpec spec =
      ealio::sim::LoadSceneFile(ealio::sim::ResolveSceneFile(name, dir));
  const ealio::sim::Trajectory traj(spec.trajectories.at(kTrajectory.at(name)), spec.terrain, 1);
  ealio::sim::LidarSimulator lidar(ealio::sim::AviaModel(), Isometry3d::Identity(), 1);
  SceneFrames f;
  for (std::int64_t i = 0; i <= kMapFrames; ++i) {
    const ealio::LidarScan scan = lidar.Scan(*spec.scene, traj, kFirstFrame + i);
    const Isometry3d end_inv = traj.Pose(scan.time_end).inverse();
    std::vector<Vector3d>& l = f.lidar.emplace_back();
    std::vector<Vector3d>& w = f.world.emplace_back();
    for (const ealio::LidarPoint& p : scan.points) {
      w.push_back(traj.Pose(p.time) * p.p_lidar.cast<double>());
      l.push_back(end_inv * w.back());
    }
    f.end_pose.push_back(end_inv.inverse());
  }
  return f;
}

const SceneFrames& Frames(const std::string& name) {
  static std::map<std::string, SceneFrames> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, MakeFrames(name)).first;
  return it->second;
}

const std::vector<Vector3d>& QueryFrame(const std::string& name) {
  return Frames(name).lidar.back();
}

// The argument is the thread count (ThreadPool); 1 runs on the caller alone.
void BM_Prepare(benchmark::State& state, const std::string& scene) {
  ealio::ThreadPool pool(static_cast<int>(state.range(0)));
  const ealio::lio::ScanPreparation prep(Params().preprocess, Params().normals,
                                         Isometry3d::Identity(), &pool);
  const std::vector<Vector3d>& points = QueryFrame(scene);
  int stable = 0;
  for (auto _ : state) {
    const ealio::lio::PreparedScan out = prep.Prepare(0.0, points, /*with_normals=*/true);
    stable = out.stable_normals;
    benchmark::DoNotOptimize(out.body.points.data());
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["stable_normals"] = stable;
}
BENCHMARK_CAPTURE(BM_Prepare, garden, std::string("garden"))
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Prepare, trail, std::string("trail"))
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond);

void BM_PrepareWithoutNormals(benchmark::State& state, const std::string& scene) {
  const ealio::lio::ScanPreparation prep(Params().preprocess, Params().normals,
                                         Isometry3d::Identity());
  const std::vector<Vector3d>& points = QueryFrame(scene);
  for (auto _ : state) {
    const ealio::lio::PreparedScan out = prep.Prepare(0.0, points, /*with_normals=*/false);
    benchmark::DoNotOptimize(out.body.points.data());
  }
}
BENCHMARK_CAPTURE(BM_PrepareWithoutNormals, garden, std::string("garden"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PrepareWithoutNormals, trail, std::string("trail"))
    ->Unit(benchmark::kMillisecond);

// The map of the frames before the query frame, and the query frame's downsampled points in
// the world frame.
struct SearchFixture {
  ealio::mapping::VoxelMap map;
  std::vector<Vector3d> queries;
  explicit SearchFixture(const SceneFrames& f) : map(Params().map) {
    for (int i = 0; i < kMapFrames; ++i) map.Insert(f.world[i]);
    const ealio::mapping::PreprocessedScan pre =
        ealio::mapping::Preprocess(f.lidar.back(), Params().preprocess);
    for (const Vector3d& p : pre.points) queries.push_back(f.end_pose.back() * p);
  }
};

SearchFixture& Search(const std::string& scene) {
  static std::map<std::string, std::unique_ptr<SearchFixture>> cache;
  std::unique_ptr<SearchFixture>& f = cache[scene];
  if (!f) f = std::make_unique<SearchFixture>(Frames(scene));
  return *f;
}

// Times `find(search, q)` (true when a target was found) over the query frame's points.
template <typename Find>
void TimeSearches(benchmark::State& state, const std::string& scene, Find find) {
  SearchFixture& f = Search(scene);
  const ealio::mapping::CorrespondenceSearch search(f.map, Params().correspondence);
  int found = 0;
  for (auto _ : state) {
    found = 0;
    for (const Vector3d& q : f.queries) found += find(search, q);
  }
  state.counters["queries"] = static_cast<double>(f.queries.size());
  state.counters["found"] = found;
}

void BM_PlaneSearch(benchmark::State& state, const std::string& scene) {
  TimeSearches(state, scene, [](const ealio::mapping::CorrespondenceSearch& s, const Vector3d& q) {
    ealio::mapping::PlaneTarget t;
    const bool ok = s.FindPlane(q, Vector3d::Zero(), &t);
    benchmark::DoNotOptimize(t);
    return ok;
  });
}
BENCHMARK_CAPTURE(BM_PlaneSearch, garden, std::string("garden"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlaneSearch, trail, std::string("trail"))->Unit(benchmark::kMillisecond);

void BM_GicpSearch(benchmark::State& state, const std::string& scene) {
  TimeSearches(state, scene, [](const ealio::mapping::CorrespondenceSearch& s, const Vector3d& q) {
    ealio::mapping::GicpTarget t;
    const bool ok = s.FindGicpTarget(q, &t);
    benchmark::DoNotOptimize(t);
    return ok;
  });
}
BENCHMARK_CAPTURE(BM_GicpSearch, garden, std::string("garden"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GicpSearch, trail, std::string("trail"))->Unit(benchmark::kMillisecond);

}  // namespace
