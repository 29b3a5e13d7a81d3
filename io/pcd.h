// Point-cloud maps as binary PCD files (PCL's pcl::PointXYZI layout: x y z intensity
// float32), readable by pcl_viewer, CloudCompare and PCL's loaders. A map may carry one more
// field, `time` (float64 seconds: when the point entered the map), which those loaders skip.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"

namespace ealio::io {

struct PcdPoint {
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  float intensity = 0.0f;
  double time = std::numeric_limits<double>::quiet_NaN();  // NaN: not known
};

// Streams a binary PCD of x y z intensity (float32) and time (float64), 24 bytes a point, to
// a file, the header first: a map of millions of points is written without a copy of them
// in memory (PCL's writer wanted two, and they were the run's peak memory).
class PcdStreamWriter {
 public:
  // Creates (truncates) `path` for `num_points` points. Throws IoError(kWriteFailed).
  PcdStreamWriter(const std::string& path, std::size_t num_points);
  ~PcdStreamWriter();
  PcdStreamWriter(const PcdStreamWriter&) = delete;
  PcdStreamWriter& operator=(const PcdStreamWriter&) = delete;

  void Add(const PcdPoint& point);
  // Flushes and closes; throws IoError(kWriteFailed) if a write failed or the number of
  // points added is not the one announced.
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes (truncates) a binary PCD, with the `time` field if `with_time`. Throws
// IoError(kWriteFailed) naming the file.
void WritePcd(const std::string& path, const std::vector<PcdPoint>& points, bool with_time = false);
// The points of a scan, in its LiDAR frame.
void WritePcd(const std::string& path, const LidarScan& scan);

// Reads a PCD with at least x y z (intensity 0 if absent; time, float32 or float64, NaN if
// absent). Throws IoError(kFileMissing) or IoError(kBadFormat).
std::vector<PcdPoint> ReadPcd(const std::string& path);

}  // namespace ealio::io
