// ealio_long_run: a long simulated sequence streamed straight from the simulator into
// lio::Odometry (no bag), checking that memory and per-scan time stay flat once the voxel map
// is full and that the estimated attitudes stay unit quaternions. The scene's closed
// trajectory loops, so any duration works.
//   ealio_long_run --scene garden --minutes 60 --out long_garden.csv
//   ealio_long_run --scene garden --minutes 60 --map_capacity 20000 --out long_small.csv
//       --max_rss_slope_mb_per_hour 100 --max_time_slope_ms_per_hour 20 --max_quat_error 1e-9
// One CSV row per --row_seconds of data: scans, RSS now (VmRSS) and peak (VmHWM), map voxels,
// median and p99 of the per-scan time (wall, as Odometry reports it, and the CPU time of the
// odometry calls on this thread, which the load of other processes barely changes), and the
// largest | |q| - 1 | of the estimates. The summary fits lines over the rows after the map
// reached its capacity; exit status 1 if a given threshold is exceeded, 2 on an error.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "apps/flags.h"
#include "core/types.h"
#include "io/livox_message.h"
#include "lio/config.h"
#include "lio/memory_retention.h"
#include "lio/odometry.h"
#include "sim/imu_model.h"
#include "sim/lidar_simulator.h"
#include "sim/random.h"
#include "sim/scene_loader.h"
#include "sim/sequence.h"
#include "sim/trajectory.h"

DEFINE_string(scene, "garden", "scene name (config/scenes/NAME.yaml) or path to a scene .yaml");
DEFINE_string(trajectory, "", "trajectory of the scene (default: its first)");
DEFINE_string(config, "", "odometry configuration (default: sim_avia.yaml of the config dir)");
DEFINE_double(minutes, 60.0, "minutes of simulated data");
DEFINE_uint64(seed, 1, "seed of the sensor noise and vibration (as ealio_sim --seed)");
DEFINE_int32(map_capacity, 0, "> 0: overrides map.capacity (voxels) of the configuration");
DEFINE_double(row_seconds, 60.0, "seconds of data per CSV row");
DEFINE_string(out, "", "CSV file of the rows (optional)");
DEFINE_double(max_rss_slope_mb_per_hour, -1.0, ">= 0: fail above this RSS slope");
DEFINE_double(max_time_slope_ms_per_hour, -1.0,
              ">= 0: fail above this slope of the per-row median CPU time per scan");
DEFINE_double(max_quat_error, -1.0, ">= 0: fail if any | |q| - 1 | of an estimate exceeds this");

namespace {

using ealio::ImuSample;
using ealio::LidarScan;

constexpr double kTimeOffset = 1666000000.0;  // s, epoch-like stamps as the bags carry

double ClockSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double ThreadCpuSeconds() { return ClockSeconds(CLOCK_THREAD_CPUTIME_ID); }

// A "VmRSS:   1234 kB" line of /proc/self/status, in MB.
double ProcStatusMb(const std::string& key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.compare(0, key.size() + 1, key + ":") == 0) {
      return std::stod(line.substr(key.size() + 1)) / 1024.0;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The Avia and its BMI088 of the simulator's "avia" rig, with the seeds GenerateSequence uses,
// as ealio types: each scan goes through the Livox CustomMsg encoding a bag would hold, so
// Odometry sees the scans ealio_run would read (ns times, 8-bit reflectivity).
class SimulatedAvia {
 public:
  SimulatedAvia(const std::string& scene_name, const std::string& trajectory_name,
                std::uint64_t seed)
      : scene_(ealio::sim::LoadSceneFile(
            ealio::sim::ResolveSceneFile(scene_name, ealio::sim::DefaultConfigDir()))),
        trajectory_name_(trajectory_name.empty() ? scene_.trajectories.begin()->first
                                                 : trajectory_name),
        rig_(ealio::sim::MakeRig("avia")),
        trajectory_(TrajectoryOf(scene_, trajectory_name_), scene_.terrain,
                    ealio::sim::MixBits(seed * 7 + 1)),
        imu_(rig_.imus.front().model, rig_.imus.front().T_body_imu,
             ealio::sim::MixBits(seed * 7 + 2)),
        lidar_(rig_.lidars.front().model, rig_.lidars.front().T_body_lidar,
               ealio::sim::MixBits(seed * 7 + 5)) {}

  // The IMU samples up to the end of frame `k` (those not given before), then frame k.
  void Frame(std::int64_t k, std::vector<ImuSample>* imu, LidarScan* scan) {
    const double t_end = static_cast<double>(k + 1) / lidar_.model().frame_rate;
    imu->clear();
    while (static_cast<double>(imu_k_) / imu_.params().rate <= t_end + 1e-9) {
      ImuSample s =
          imu_.Measure(trajectory_.Evaluate(static_cast<double>(imu_k_) / imu_.params().rate));
      s.time += kTimeOffset;
      imu->push_back(s);
      ++imu_k_;
    }
    const LidarScan raw = lidar_.Scan(*scene_.scene, trajectory_, k, kTimeOffset);
    std::uint64_t dropped = 0;
    *scan = ealio::io::DecodeLivoxCloud(
        ealio::io::EncodeLivoxCloud(raw, rig_.lidars.front().frame_id), "simulated scan", &dropped);
  }

  double frame_rate() const { return lidar_.model().frame_rate; }
  const Eigen::Isometry3d& T_imu_lidar() const { return rig_.lidars.front().T_body_lidar; }
  const std::string& trajectory_name() const { return trajectory_name_; }
  double path_length() const { return trajectory_.path_length(); }

 private:
  static ealio::sim::TrajectoryParams TrajectoryOf(const ealio::sim::SceneSpec& scene,
                                                   const std::string& name) {
    const auto it = scene.trajectories.find(name);
    if (it == scene.trajectories.end()) {
      throw std::invalid_argument(scene.file + ": no trajectory '" + name + "'");
    }
    return it->second;
  }

  ealio::sim::SceneSpec scene_;
  std::string trajectory_name_;
  ealio::sim::Rig rig_;
  ealio::sim::Trajectory trajectory_;
  ealio::sim::ImuSimulator imu_;
  ealio::sim::LidarSimulator lidar_;
  std::int64_t imu_k_ = 0;
};

// CPU time spent inside the odometry calls; readable from the estimate callback, which runs
// inside such a call.
class CpuMeter {
 public:
  void Begin() { begin_ = ThreadCpuSeconds(); }
  void End() {
    spent_ += ThreadCpuSeconds() - begin_;
    begin_ = -1.0;
  }
  double Now() const { return spent_ + (begin_ >= 0.0 ? ThreadCpuSeconds() - begin_ : 0.0); }

 private:
  double spent_ = 0.0;
  double begin_ = -1.0;
};

double Percentile(std::vector<double> v, double fraction) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto k = static_cast<std::ptrdiff_t>(std::ceil(fraction * static_cast<double>(v.size())));
  const auto nth = v.begin() + std::clamp<std::ptrdiff_t>(k - 1, 0, v.size() - 1);
  std::nth_element(v.begin(), nth, v.end());
  return *nth;
}

// Least-squares slope of y over x; NaN with fewer than two distinct x.
double Slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  }
  const double d = n * sxx - sx * sx;
  return x.size() < 2 || d <= 0 ? std::numeric_limits<double>::quiet_NaN()
                                : (n * sxy - sx * sy) / d;
}

struct Row {
  double start_min = 0.0, end_min = 0.0;  // data time
  int scans = 0;
  int lidar_used = 0;
  double rss_mb = 0.0, peak_rss_mb = 0.0;
  std::size_t map_voxels = 0;
  double wall_median = 0.0, wall_p99 = 0.0, cpu_median = 0.0, cpu_p99 = 0.0;  // ms per scan
  double quat_error = 0.0;
  double elapsed_s = 0.0;  // wall time since the start of the run
};

// The per-scan figures of the row being filled.
struct RowAccumulator {
  std::vector<double> wall_ms, cpu_ms;
  int lidar_used = 0;
  double quat_error = 0.0;
};

class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path) {
    if (path.empty()) return;
    f_ = std::fopen(path.c_str(), "w");
    if (!f_) throw std::runtime_error(path + ": cannot write");
    std::fprintf(f_,
                 "minute,scans,lidar_used,rss_mb,peak_rss_mb,map_voxels,time_median_ms,"
                 "time_p99_ms,cpu_median_ms,cpu_p99_ms,max_quat_error,elapsed_s\n");
  }
  ~CsvWriter() {
    if (f_) std::fclose(f_);
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  void Write(const Row& r) {
    if (!f_) return;
    std::fprintf(f_, "%.3f,%d,%d,%.2f,%.2f,%zu,%.3f,%.3f,%.3f,%.3f,%.3g,%.1f\n", r.end_min, r.scans,
                 r.lidar_used, r.rss_mb, r.peak_rss_mb, r.map_voxels, r.wall_median, r.wall_p99,
                 r.cpu_median, r.cpu_p99, r.quat_error, r.elapsed_s);
    std::fflush(f_);  // a killed run keeps its rows
  }

 private:
  std::FILE* f_ = nullptr;
};

bool Exceeds(double value, double limit) { return limit >= 0.0 && !(value <= limit); }

int Run() {
  if (!(FLAGS_minutes > 0.0)) throw std::invalid_argument("--minutes must be > 0");
  if (!(FLAGS_row_seconds > 0.0)) throw std::invalid_argument("--row_seconds must be > 0");
  const std::string config_path =
      FLAGS_config.empty() ? ealio::sim::DefaultConfigDir() + "/sim_avia.yaml" : FLAGS_config;
  ealio::lio::Config config = ealio::lio::LoadConfig(config_path);
  if (FLAGS_map_capacity > 0) config.odometry.map.capacity = FLAGS_map_capacity;

  SimulatedAvia sim(FLAGS_scene, FLAGS_trajectory, FLAGS_seed);
  if (!config.odometry.T_imu_lidar.isApprox(sim.T_imu_lidar(), 1e-9)) {
    throw std::invalid_argument(config_path + ": extrinsics.imu_lidar is not the simulated Avia's");
  }
  ealio::lio::Odometry odometry(config.odometry);
  const std::size_t capacity = odometry.map().capacity();
  std::fprintf(stderr,
               "ealio_long_run: scene %s, trajectory %s (loop %.0f m), %.1f min of data, "
               "map capacity %zu voxels, config %s\n",
               FLAGS_scene.c_str(), sim.trajectory_name().c_str(), sim.path_length(), FLAGS_minutes,
               capacity, config_path.c_str());

  CsvWriter csv(FLAGS_out);
  std::vector<Row> rows;
  RowAccumulator acc;
  CpuMeter meter;
  double cpu_at_last_estimate = 0.0;
  double max_quat_error = 0.0;
  double capacity_reached_min = -1.0;  // data time the map first held `capacity` voxels
  std::size_t max_voxels = 0;
  const double wall_start = ClockSeconds(CLOCK_MONOTONIC);
  auto elapsed = [wall_start] { return ClockSeconds(CLOCK_MONOTONIC) - wall_start; };
  auto close_row = [&](double start_s, double end_s) {
    Row r;
    r.start_min = start_s / 60.0;
    r.end_min = end_s / 60.0;
    r.scans = static_cast<int>(acc.wall_ms.size());
    r.lidar_used = acc.lidar_used;
    r.rss_mb = ProcStatusMb("VmRSS");
    r.peak_rss_mb = ProcStatusMb("VmHWM");
    r.map_voxels = odometry.map().size();
    r.wall_median = Percentile(acc.wall_ms, 0.5);
    r.wall_p99 = Percentile(acc.wall_ms, 0.99);
    r.cpu_median = Percentile(acc.cpu_ms, 0.5);
    r.cpu_p99 = Percentile(acc.cpu_ms, 0.99);
    r.quat_error = acc.quat_error;
    r.elapsed_s = elapsed();
    csv.Write(r);
    std::fprintf(stderr,
                 "  %6.2f min  %4d scans  RSS %7.1f MB (peak %7.1f)  map %7zu  "
                 "scan %6.1f / %6.1f ms (cpu %6.1f / %6.1f)  |q|-1 %.1e  [%.0f s]\n",
                 r.end_min, r.scans, r.rss_mb, r.peak_rss_mb, r.map_voxels, r.wall_median,
                 r.wall_p99, r.cpu_median, r.cpu_p99, r.quat_error, r.elapsed_s);
    rows.push_back(r);
    acc = RowAccumulator();
  };

  odometry.SetCallback([&](const ealio::lio::Estimate& e) {
    const double now = meter.Now();
    acc.cpu_ms.push_back(1e3 * (now - cpu_at_last_estimate));
    cpu_at_last_estimate = now;
    acc.wall_ms.push_back(e.timings.total);
    acc.lidar_used += e.lidar_used ? 1 : 0;
    const double q_error = std::abs(e.state.q_world_imu.coeffs().norm() - 1.0);
    acc.quat_error = std::max(acc.quat_error, q_error);
    max_quat_error = std::max(max_quat_error, q_error);
    const std::size_t voxels = odometry.map().size();
    max_voxels = std::max(max_voxels, voxels);
    if (capacity_reached_min < 0.0 && voxels >= capacity) {
      capacity_reached_min = (e.time - kTimeOffset) / 60.0;
    }
  });

  const double duration_s = FLAGS_minutes * 60.0;
  const auto frames = static_cast<std::int64_t>(std::floor(duration_s * sim.frame_rate() + 1e-9));
  double row_start = 0.0;
  std::vector<ImuSample> imu;
  LidarScan scan;
  for (std::int64_t k = 0; k < frames; ++k) {
    const double frame_end = static_cast<double>(k + 1) / sim.frame_rate();
    sim.Frame(k, &imu, &scan);
    meter.Begin();
    for (const ImuSample& s : imu) odometry.AddImu(s);
    odometry.AddScan(scan);
    meter.End();
    if (frame_end >= row_start + FLAGS_row_seconds - 1e-9 || k + 1 == frames) {
      close_row(row_start, frame_end);
      row_start = frame_end;
    }
  }

  // The fit: the rows that start once the map is full; if it never filled, the second half.
  std::vector<double> hours, rss, cpu, wall;
  const bool filled = capacity_reached_min >= 0.0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const bool take =
        filled ? rows[i].start_min >= capacity_reached_min - 1e-9 : 2 * i >= rows.size();
    if (!take) continue;
    hours.push_back(rows[i].end_min / 60.0);
    rss.push_back(rows[i].rss_mb);
    cpu.push_back(rows[i].cpu_median);
    wall.push_back(rows[i].wall_median);
  }
  const double rss_slope = Slope(hours, rss);
  const double cpu_slope = Slope(hours, cpu);
  const double wall_slope = Slope(hours, wall);
  double peak = 0.0;
  for (const Row& r : rows) peak = std::max(peak, r.peak_rss_mb);

  std::printf("ealio_long_run summary: %.1f min of data, %zu rows, %.0f s wall\n", FLAGS_minutes,
              rows.size(), elapsed());
  if (filled) {
    std::printf("  map reached its capacity (%zu voxels) at %.2f min; fit over %zu rows after\n",
                capacity, capacity_reached_min, hours.size());
  } else {
    std::printf(
        "  map never reached its capacity (at most %zu of %zu voxels); fit over the "
        "last %zu rows\n",
        max_voxels, capacity, hours.size());
  }
  std::printf("  peak RSS %.1f MB\n", peak);
  std::printf("  RSS slope %.1f MB/h\n", rss_slope);
  std::printf("  per-scan time slope %.2f ms/h (CPU, per-row medians); wall %.2f ms/h\n", cpu_slope,
              wall_slope);
  std::printf("  max | |q| - 1 | %.3g\n", max_quat_error);

  int status = 0;
  auto check = [&status](const char* what, double value, double limit) {
    if (!Exceeds(value, limit)) return;
    std::printf("FAIL: %s %.6g exceeds %.6g\n", what, value, limit);
    status = 1;
  };
  check("RSS slope (MB/h)", rss_slope, FLAGS_max_rss_slope_mb_per_hour);
  check("per-scan time slope (ms/h)", cpu_slope, FLAGS_max_time_slope_ms_per_hour);
  check("quaternion norm error", max_quat_error, FLAGS_max_quat_error);
  if (status == 0) std::printf("ok\n");
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  ealio::apps::ParseFlags(
      &argc, &argv,
      "ealio_long_run --scene garden --minutes 60 [--map_capacity N] [--row_seconds 60]\n"
      "       [--out rows.csv] [--max_rss_slope_mb_per_hour X] [--max_time_slope_ms_per_hour Y]\n"
      "       [--max_quat_error Z]",
      __FILE__);
  ealio::lio::RetainFreedMemory();  // as ealio_run does
  try {
    return Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ealio_long_run: error: %s\n", e.what());
    return 2;
  }
}
