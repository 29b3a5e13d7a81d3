#include "lio/run_writer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

#include "io/io_error.h"
#include "io/pcd.h"

namespace ealio::lio {
namespace {

// How often (seconds of data) summary.json is refreshed during a run.
constexpr double kSummaryPeriod = 5.0;

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "\"";
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

// The angle between the world gravity used and the world's -z; 0 for a zero vector (no
// estimate yet).
double GravityTiltDeg(const Eigen::Vector3d& g) {
  const double n = g.norm();
  if (!(n > 0.0)) return 0.0;
  return std::acos(std::clamp(-g.z() / n, -1.0, 1.0)) * 180.0 / M_PI;
}

std::string Fixed(double v, int digits = 3) {
  std::ostringstream ss;
  ss << std::fixed << std::setprecision(digits) << v;
  return ss.str();
}

// A folder that held another run's results keeps none of them: a summary, a map or an
// evaluation beside this run's trajectory would describe a run that is not this one.
void RemoveStaleOutputs(const std::string& dir) {
  for (const std::string& name : RunWriter::RunOutputs()) {
    for (const std::string& path : {dir + "/" + name, dir + "/" + name + ".tmp"}) {
      std::error_code ec;
      std::filesystem::remove(path, ec);
      if (ec) throw io::IoError(io::IoErrorCode::kWriteFailed, path + ": cannot be removed");
    }
  }
}

// Writes `text` to `path` through a temporary that is renamed only after a checked close:
// the close flushes the buffer, and a full disk shows only there.
void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::ofstream out(tmp, std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw io::IoError(io::IoErrorCode::kWriteFailed, tmp + ": write failed (disk full?)");
  }
  std::filesystem::rename(tmp, path);
}

// PCL writes a binary PCD through a memory map, where a full disk is a SIGBUS, not an error:
// the space is checked first.
void CheckFreeSpace(const std::string& dir, std::uint64_t bytes, const std::string& what) {
  struct statvfs fs = {};
  if (::statvfs(dir.c_str(), &fs) != 0) return;  // unknown: let the write report it
  const std::uint64_t free_bytes = static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize;
  if (free_bytes < bytes) {
    throw io::IoError(io::IoErrorCode::kWriteFailed, what + ": needs " + std::to_string(bytes) +
                                                         " bytes, " + std::to_string(free_bytes) +
                                                         " free on the disk");
  }
}

}  // namespace

const std::vector<std::string>& RunWriter::RunOutputs() {
  static const std::vector<std::string> names = {
      "trajectory.tum", "scans.csv", "summary.json",     "map.pcd",
      "odometry.bag",   "ape.json",  "ape_per_pose.csv", "config_used.yaml"};
  return names;
}

// Takes the folder's lock, or throws RunFolderBusy. flock() is released by the kernel when
// the process ends, so a killed run never leaves the folder locked.
RunWriter::FolderLock::FolderLock(const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/.ealio_run.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io::IoError(io::IoErrorCode::kWriteFailed, path + ": cannot be created");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw RunFolderBusy(dir +
                        ": another ealio_run is writing into this folder; choose another --out");
  }
}

RunWriter::FolderLock::~FolderLock() { ::close(fd_); }

RunWriter::RunWriter(const std::string& dir, const RunInfo& info,
                     const Eigen::Isometry3d& T_imu_out)
    : dir_(dir),
      lock_(dir),
      info_(info),
      T_imu_out_(T_imu_out),
      trajectory_((RemoveStaleOutputs(dir), dir + "/trajectory.tum")) {
  scans_.open(dir + "/scans.csv", std::ios::trunc);
  if (!scans_) {
    throw io::IoError(io::IoErrorCode::kWriteFailed, dir + "/scans.csv: cannot be created");
  }
  scans_ << CsvHeader() << '\n' << std::flush;
  WriteSummary("running");
}

std::string RunWriter::CsvHeader() {
  return "time,lidar_used,points_raw,points_filtered,points_downsampled,stable_normals,gicp,"
         "point_to_plane,angle,solver_iterations,solver_ok,inserted,forced_insert,map_voxels," +
         degeneracy::ScanReportCsvHeader() +
         ",t_undistort_ms,t_preprocess_ms,t_associate_ms,t_solve_ms,t_degeneracy_ms,t_map_ms,"
         "t_marginalize_ms,t_total_ms,warnings,vx,vy,vz,bax,bay,baz,bgx,bgy,bgz,reset,still,"
         "weak_directions,gravity_tilt_deg,correction_m,noise_share";
}

std::string RunWriter::CsvRow(const Estimate& e) {
  std::ostringstream ss;
  ss << std::setprecision(15) << e.time << ',' << e.lidar_used << ',' << e.points_raw << ','
     << e.points_filtered << ',' << e.points_downsampled << ',' << e.stable_normals << ',' << e.gicp
     << ',' << e.point_to_plane << ',' << e.angle << ',' << e.solver_iterations << ','
     << e.solver_ok << ',' << e.inserted << ',' << e.forced_insert << ',' << e.map_voxels << ',';
  if (e.has_degeneracy) {
    ss << degeneracy::ScanReportCsvRow(e.degeneracy);
  } else {  // an IMU-only scan has no assessment: empty fields, same count
    const std::string header = degeneracy::ScanReportCsvHeader();
    ss << std::string(std::count(header.begin(), header.end(), ','), ',');
  }
  const StageTimings& t = e.timings;
  for (double v : {t.undistort, t.preprocess, t.associate, t.solve, t.degeneracy, t.map,
                   t.marginalize, t.total}) {
    ss << ',' << Fixed(v);
  }
  ss << ',' << e.warnings.size();
  for (const Eigen::Vector3d* v : {&e.state.v_world, &e.state.bias_acc, &e.state.bias_gyro}) {
    ss << ',' << Fixed(v->x(), 6) << ',' << Fixed(v->y(), 6) << ',' << Fixed(v->z(), 6);
  }
  ss << ',' << ToString(e.reset) << ',' << e.still << ',' << e.weak_directions << ','
     << Fixed(GravityTiltDeg(e.gravity_world), 4) << ',' << Fixed(e.correction, 6) << ',';
  if (std::isfinite(e.noise_share)) ss << Fixed(e.noise_share, 4);  // else empty: unknown
  return ss.str();
}

void RunWriter::Add(const Estimate& e) {
  const Eigen::Isometry3d T_out = e.state.Pose() * T_imu_out_;
  trajectory_.Append({e.time, Eigen::Quaterniond(T_out.linear()), T_out.translation()});
  scans_ << CsvRow(e) << '\n' << std::flush;
  if (!scans_) throw io::IoError(io::IoErrorCode::kWriteFailed, dir_ + "/scans.csv: write failed");

  if (totals_.empty()) first_time_ = e.time;
  last_time_ = e.time;
  // The scans whose one map Insert touched a voxel are the map's stamps 1, 2, ... in order
  // (mapping::VoxelMap::stamps()); their times date the map's points.
  const degeneracy::ScanDegeneracyReport& d = e.degeneracy;
  if (d.voxels_created + d.voxels_updated + d.voxels_replaced + d.voxels_refused > 0) {
    stamp_times_.push_back(e.time);
  }
  totals_.push_back(e.timings.total);
  for (auto [sum, v] : {std::pair{&sums_.undistort, e.timings.undistort},
                        {&sums_.preprocess, e.timings.preprocess},
                        {&sums_.associate, e.timings.associate},
                        {&sums_.solve, e.timings.solve},
                        {&sums_.degeneracy, e.timings.degeneracy},
                        {&sums_.map, e.timings.map},
                        {&sums_.marginalize, e.timings.marginalize},
                        {&sums_.total, e.timings.total}}) {
    *sum += v;
  }
  gated_ += e.has_degeneracy && e.degeneracy.gated;
  forced_ += e.forced_insert;
  imu_only_ += !e.lidar_used;
  warnings_ += static_cast<int>(e.warnings.size());
  if (e.reset != DivergenceReason::kNone) resets_.push_back({e.time, ToString(e.reset)});
  if (e.time - last_summary_time_ >= kSummaryPeriod) {
    last_summary_time_ = e.time;
    WriteSummary("running");
  }
}

std::string RunWriter::OneLineSummary() const {
  std::ostringstream ss;
  ss << totals_.size() << " scans (" << gated_ << " gated, " << forced_ << " forced, " << imu_only_
     << " not registered, " << resets_.size() << (resets_.size() == 1 ? " restart" : " restarts")
     << ")";
  if (!totals_.empty()) ss << ", " << Fixed(Percentile(totals_, 0.5), 1) << " ms a scan (median)";
  return ss.str();
}

void RunWriter::WriteConfigUsed(const std::string& yaml) {
  WriteFileAtomically(dir_ + "/config_used.yaml", yaml);
}

std::string RunWriter::InferredJson() const {
  std::string out;
  for (const std::string& key : info_.inferred) out += (out.empty() ? "" : ", ") + JsonString(key);
  return out;
}

void RunWriter::WriteSummary(const std::string& status, const std::vector<std::string>& notes) {
  const double n = std::max<size_t>(1, totals_.size());
  const double duration = last_time_ - first_time_;
  std::ostringstream j;
  j << "{\n  \"status\": " << JsonString(status) << ",\n  \"bag\": " << JsonString(info_.bag)
    << ",\n  \"config\": " << JsonString(info_.config) << ",\n  \"inferred\": [" << InferredJson()
    << "]"
    << ",\n  \"mode\": " << JsonString(info_.mode)
    << ",\n  \"trajectory_frame\": " << JsonString(info_.frame)
    << (info_.map_poses.empty() ? "" : ",\n  \"map_poses\": " + JsonString(info_.map_poses))
    << ",\n  \"window_size\": " << info_.window_size << ",\n  \"scans\": " << totals_.size()
    << ",\n  \"duration_s\": " << Fixed(duration) << ",\n  \"gated_scans\": " << gated_
    << ",\n  \"forced_inserts\": " << forced_ << ",\n  \"imu_only_scans\": " << imu_only_
    << ",\n  \"lidar_scans\": " << totals_.size() - imu_only_ << ",\n  \"warnings\": " << warnings_
    << ",\n  \"resets\": " << resets_.size() << ",\n  \"reset_events\": [" << ResetEventsJson()
    << "]"
    << ",\n  \"time_ms\": {\"median\": " << Fixed(Percentile(totals_, 0.5))
    << ", \"p99\": " << Fixed(Percentile(totals_, 0.99))
    << ", \"max\": " << Fixed(Percentile(totals_, 1.0)) << "},\n  \"stage_mean_ms\": {"
    << "\"undistort\": " << Fixed(sums_.undistort / n)
    << ", \"preprocess\": " << Fixed(sums_.preprocess / n)
    << ", \"associate\": " << Fixed(sums_.associate / n)
    << ", \"solve\": " << Fixed(sums_.solve / n)
    << ", \"degeneracy\": " << Fixed(sums_.degeneracy / n) << ", \"map\": " << Fixed(sums_.map / n)
    << ", \"marginalize\": " << Fixed(sums_.marginalize / n)
    << ", \"total\": " << Fixed(sums_.total / n) << "},\n  \"notes\": [";
  for (size_t i = 0; i < notes.size(); ++i) j << (i ? ", " : "") << JsonString(notes[i]);
  j << "]\n}\n";
  WriteFileAtomically(dir_ + "/summary.json", j.str());  // a reader never sees half a file
}

std::string RunWriter::ResetEventsJson() const {
  std::ostringstream j;
  j << std::setprecision(15);
  for (size_t i = 0; i < resets_.size(); ++i) {
    j << (i ? ", " : "") << "{\"time\": " << resets_[i].first
      << ", \"reason\": " << JsonString(resets_[i].second) << "}";
  }
  return j.str();
}

double RunWriter::StampTime(std::uint32_t stamp) const {
  return stamp >= 1 && stamp <= stamp_times_.size() ? stamp_times_[stamp - 1]
                                                    : std::numeric_limits<double>::quiet_NaN();
}

void RunWriter::WriteMap(const mapping::VoxelMap& map) {
  std::size_t count = 0;
  map.ForEachVoxel([&](const mapping::Voxel& v) { count += v.num_points; });
  // Write then rename, like summary.json: a run killed while writing keeps no half map.
  const std::string path = dir_ + "/map.pcd", tmp = path + ".tmp";
  try {
    // 24 bytes a point (x y z intensity float32, time float64) and a header of a few hundred
    // bytes.
    CheckFreeSpace(dir_, 24 * count + 4096, path);
    if (count == 0) {
      io::WritePcd(tmp, {}, /*with_time=*/true);
    } else {
      // Streamed from the voxels: no copy of the map's points is held while writing.
      io::PcdStreamWriter writer(tmp, count);
      // intensity: the voxel's confidence q_v; time: the end of the scan that inserted it.
      map.ForEachVoxel([&](const mapping::Voxel& v) {
        for (int i = 0; i < v.num_points; ++i) {
          io::PcdPoint q;
          q.p = v.Point(i).cast<float>();
          q.intensity = static_cast<float>(v.confidence);
          q.time = StampTime(v.stamps[i]);
          writer.Add(q);
        }
      });
      writer.Close();
    }
    std::filesystem::rename(tmp, path);
  } catch (const std::exception&) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

}  // namespace ealio::lio
