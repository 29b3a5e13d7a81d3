// Reading an Avia-like bag: 24,000 points per CustomMsg scan at 10 Hz and 200 Hz IMU.
// The argument is the bag's length in seconds (4.6 MB per second of data); the default is
// small; EALIO_IO_BENCH_SECONDS=110 adds a run on a ~500 MB bag (generated once in /tmp).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "io/bag_reader.h"
#include "io/bag_writer.h"

namespace {

constexpr double kT0 = 1600000000.0;

// Peak resident memory of this process so far, kB (Linux /proc/self/status VmHWM).
double PeakRssKb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      in >> kb;
      return kb;
    }
  }
  return 0;
}

std::string MakeBag(int seconds) {
  const std::string path = "/tmp/ealio_io_benchmark_" + std::to_string(seconds) + "s.bag";
  if (std::ifstream(path).good()) return path;
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-50.0f, 50.0f);
  ealio::io::BagWriter w(path, ealio::io::BagCompression::kNone);
  for (int k = 0; k < seconds * 10; ++k) {
    const double t = kT0 + 0.1 * k;
    for (int j = 0; j < 20; ++j) {
      ealio::ImuSample s;
      s.time = t + 0.005 * j;
      s.acc.z() = 9.81;
      w.WriteImu("/livox/imu", s, "imu", 1.0 / 9.80665);
    }
    ealio::LidarScan scan;
    scan.time_begin = t;
    scan.time_end = t + 0.1;
    scan.points.resize(24000);
    for (int i = 0; i < 24000; ++i) {
      auto& p = scan.points[i];
      p.p_lidar = Eigen::Vector3f(u(rng), u(rng), u(rng));
      p.time = t + 0.1 * i / 24000.0;
      p.line = static_cast<std::uint8_t>(i % 6);
    }
    w.WriteLivox("/livox/lidar", scan, "livox");
  }
  return path;
}

void BM_ReadAviaBag(benchmark::State& state) {
  const std::string path = MakeBag(static_cast<int>(state.range(0)));
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  const auto bytes = static_cast<std::int64_t>(f.tellg());
  const double rss_before = PeakRssKb();
  std::int64_t points = 0;
  for (auto _ : state) {
    ealio::io::BagReaderParams params;
    params.imu_acc_scale = 9.80665;
    ealio::io::BagReader reader(path, params);
    ealio::io::BagMessage msg;
    while (reader.Next(&msg)) benchmark::DoNotOptimize(msg.scan.points.data());
    points += static_cast<std::int64_t>(reader.stats().points);
  }
  state.SetBytesProcessed(bytes * state.iterations());
  state.SetItemsProcessed(points);
  state.counters["bag_MB"] = bytes / 1e6;
  state.counters["peak_rss_before_MB"] = rss_before / 1e3;
  state.counters["peak_rss_after_MB"] = PeakRssKb() / 1e3;
}
BENCHMARK(BM_ReadAviaBag)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

const bool kLargeRegistered = [] {
  const char* seconds = std::getenv("EALIO_IO_BENCH_SECONDS");
  if (seconds && std::atoi(seconds) > 0) {
    benchmark::RegisterBenchmark("BM_ReadAviaBag", BM_ReadAviaBag)
        ->Arg(std::atoi(seconds))
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->UseRealTime();
  }
  return true;
}();

}  // namespace
