// The files of a run folder, written as the run goes so that an interrupted run keeps what it
// had: trajectory.tum and scans.csv grow a flushed line per scan, summary.json is rewritten
// every few seconds of data and at the end, map.pcd is written at the end.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "io/trajectory.h"
#include "lio/odometry.h"

namespace ealio::lio {

struct RunInfo {
  std::string bag;
  std::string config;
  std::string mode;
  std::string frame;  // the frame trajectory.tum is of: imu, lidar or gt
  int window_size = 1;
};

class RunWriter {
 public:
  // Creates `dir` if needed. `T_imu_out` maps the IMU pose to the output frame's pose
  // (T_world_out = T_world_imu * T_imu_out). Throws io::IoError if files cannot be created.
  RunWriter(const std::string& dir, const RunInfo& info, const Eigen::Isometry3d& T_imu_out);

  void Add(const Estimate& estimate);
  // Rewrites summary.json with `status` ("running", "completed", "interrupted", "error: ...").
  void WriteSummary(const std::string& status, const std::vector<std::string>& notes = {});
  // Writes map.pcd with the map's points (to a temporary file renamed into place): x y z,
  // intensity = the voxel's confidence, time = the end time of the scan that inserted it.
  void WriteMap(const mapping::VoxelMap& map);

  int scans() const { return static_cast<int>(totals_.size()); }
  const std::string& dir() const { return dir_; }

  static std::string CsvHeader();
  static std::string CsvRow(const Estimate& e);

 private:
  std::string dir_;
  RunInfo info_;
  Eigen::Isometry3d T_imu_out_;
  io::TumWriter trajectory_;
  std::ofstream scans_;
  std::vector<double> totals_;  // per-scan total ms
  StageTimings sums_;
  std::string ResetEventsJson() const;
  double StampTime(std::uint32_t stamp) const;  // NaN for a stamp no scan accounts for

  int gated_ = 0, forced_ = 0, imu_only_ = 0, warnings_ = 0;
  std::vector<std::pair<double, std::string>> resets_;  // time and reason of each restart
  std::vector<double> stamp_times_;  // end time of the scan of each map stamp (8 B a scan)
  double first_time_ = 0.0, last_time_ = 0.0, last_summary_time_ = 0.0;
};

}  // namespace ealio::lio
