// Simulator speed: one Avia frame (24,000 rays with per-point poses) over the suite's
// scenes, the trajectory evaluation alone, and a whole generated demo sequence.
//   ealio_sim_benchmark --benchmark_filter=Avia
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "sim/lidar_simulator.h"
#include "sim/scene_loader.h"
#include "sim/sequence.h"

namespace {

using ealio::sim::SceneSpec;

const SceneSpec& Scene(const std::string& name) {
  static std::map<std::string, SceneSpec> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const std::string dir = ealio::sim::DefaultConfigDir();
    it = cache.emplace(name, ealio::sim::LoadSceneFile(ealio::sim::ResolveSceneFile(name, dir)))
             .first;
  }
  return it->second;
}

void BM_AviaFrame(benchmark::State& state, const std::string& scene_name) {
  const SceneSpec& spec = Scene(scene_name);
  const ealio::sim::Trajectory traj(spec.trajectories.begin()->second, spec.terrain, 1);
  ealio::sim::LidarSimulator lidar(ealio::sim::AviaModel(), Eigen::Isometry3d::Identity(), 1);
  std::int64_t frame = 100;  // driving, not in the static start
  size_t points = 0;
  for (auto _ : state) {
    const ealio::LidarScan scan = lidar.Scan(*spec.scene, traj, frame++);
    points += scan.points.size();
    benchmark::DoNotOptimize(scan.points.data());
  }
  state.counters["rays/frame"] = 24000;
  state.counters["returns/frame"] = static_cast<double>(points) / state.iterations();
  state.counters["primitives"] = static_cast<double>(spec.scene->primitives().size());
}
BENCHMARK_CAPTURE(BM_AviaFrame, garden, std::string("garden"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AviaFrame, trail, std::string("trail"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AviaFrame, tunnel, std::string("tunnel"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AviaFrame, meadow, std::string("meadow"))->Unit(benchmark::kMillisecond);

void BM_TrajectoryPose(benchmark::State& state) {
  const SceneSpec& spec = Scene("garden");
  const ealio::sim::Trajectory traj(spec.trajectories.begin()->second, spec.terrain, 1);
  double t = 10.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(traj.Pose(t));
    t += 1.0 / 240000.0;
  }
}
BENCHMARK(BM_TrajectoryPose);

// A whole sequence (bag, TUM, meta) of the garden with the Avia, per simulated second.
void BM_GardenSequence(benchmark::State& state) {
  ealio::sim::SequenceSpec spec;
  spec.name = "bench";
  spec.scene = "garden";
  spec.duration = static_cast<double>(state.range(0));
  const std::string out = (std::filesystem::temp_directory_path() / "ealio_sim_benchmark").string();
  for (auto _ : state) {
    ealio::sim::GenerateSequence(spec, out, ealio::sim::DefaultConfigDir());
  }
  state.counters["sim_s"] = spec.duration;
  std::filesystem::remove_all(out);
}
BENCHMARK(BM_GardenSequence)->Arg(10)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
