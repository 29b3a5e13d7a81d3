// The files of a run folder, written as the run goes so that an interrupted run keeps what it
// had: trajectory.tum and scans.csv grow a flushed line per scan, summary.json is rewritten
// every few seconds of data and at the end, map.pcd is written at the end.
#pragma once

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "io/trajectory.h"
#include "lio/odometry.h"

namespace ealio::lio {

// Another run is writing into the folder (it holds the folder's lock).
class RunFolderBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunInfo {
  std::string bag;
  std::string config;
  std::string mode;
  std::string frame;  // the frame trajectory.tum is of: imu, lidar or gt
  int window_size = 1;
  std::vector<std::string> inferred;  // the config keys read off the bag (config_used.yaml)
  std::string map_poses;  // the file the map was laid at the poses of (empty: the estimates)
};

class RunWriter {
 public:
  // Creates `dir` if needed and locks it (`.ealio_run.lock`, released when the process ends
  // however it ends): a second writer into the same folder throws RunFolderBusy before
  // touching a file. Then removes the outputs an earlier run left (RunOutputs()), so no file
  // of another run survives beside this one's. `T_imu_out` maps the IMU pose to the output
  // frame's pose (T_world_out = T_world_imu * T_imu_out). Throws io::IoError if files cannot
  // be created.
  RunWriter(const std::string& dir, const RunInfo& info, const Eigen::Isometry3d& T_imu_out);
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  // The files a run folder may hold from ealio_run and ealio_eval, removed at the start.
  static const std::vector<std::string>& RunOutputs();

  void Add(const Estimate& estimate);
  // Writes config_used.yaml, the complete configuration of the run.
  void WriteConfigUsed(const std::string& yaml);
  // Rewrites summary.json with `status` ("running", "completed", "degraded", "failed",
  // "interrupted", "error: ...").
  void WriteSummary(const std::string& status, const std::vector<std::string>& notes = {});
  // Writes map.pcd with the map's points (to a temporary file renamed into place; on a
  // failure the temporary is removed and io::IoError thrown): x y z, intensity = the voxel's
  // confidence, time = the end time of the scan that inserted it.
  void WriteMap(const mapping::VoxelMap& map);

  // Counts a warning not tied to an estimate (the bag reader's, the odometry's before its
  // first scan) in summary.json's "warnings".
  void CountWarning() { ++warnings_; }

  int scans() const { return static_cast<int>(totals_.size()); }
  int imu_only_scans() const { return imu_only_; }
  // The run in one line for the terminal: scans, gated and forced ones, IMU-only ones,
  // restarts, the median time per scan and the files written, e.g.
  // "1500 scans (12 gated, 1 forced, 0 IMU-only, 0 restarts), 9.8 ms a scan (median)".
  std::string OneLineSummary() const;
  const std::string& dir() const { return dir_; }

  static std::string CsvHeader();
  static std::string CsvRow(const Estimate& e);

 private:
  // The folder's lock file held open (flock is released with it), first of the members so
  // that a later one failing in the constructor still releases it.
  class FolderLock {
   public:
    explicit FolderLock(const std::string& dir);
    ~FolderLock();
    FolderLock(const FolderLock&) = delete;
    FolderLock& operator=(const FolderLock&) = delete;

   private:
    int fd_ = -1;
  };

  std::string dir_;
  FolderLock lock_;
  RunInfo info_;
  Eigen::Isometry3d T_imu_out_;
  io::TumWriter trajectory_;
  std::ofstream scans_;
  std::vector<double> totals_;  // per-scan total ms
  StageTimings sums_;
  std::string ResetEventsJson() const;
  std::string InferredJson() const;
  double StampTime(std::uint32_t stamp) const;  // NaN for a stamp no scan accounts for

  int gated_ = 0, forced_ = 0, imu_only_ = 0, warnings_ = 0;
  std::vector<std::pair<double, std::string>> resets_;  // time and reason of each restart
  std::vector<double> stamp_times_;  // end time of the scan of each map stamp (8 B a scan)
  double first_time_ = 0.0, last_time_ = 0.0, last_summary_time_ = 0.0;
};

}  // namespace ealio::lio
