// Point-cloud maps as binary PCD files (PCL's pcl::PointXYZI layout: x y z intensity
// float32), readable by pcl_viewer, CloudCompare and PCL's loaders. A map may carry one more
// field, `time` (float64 seconds: when the point entered the map), which those loaders skip.
#pragma once

#include <limits>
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

// Writes (truncates) a binary PCD, with the `time` field if `with_time`. Throws
// IoError(kWriteFailed) naming the file.
void WritePcd(const std::string& path, const std::vector<PcdPoint>& points, bool with_time = false);
// The points of a scan, in its LiDAR frame.
void WritePcd(const std::string& path, const LidarScan& scan);

// Reads a PCD with at least x y z (intensity 0 if absent; time, float32 or float64, NaN if
// absent). Throws IoError(kFileMissing) or IoError(kBadFormat).
std::vector<PcdPoint> ReadPcd(const std::string& path);

}  // namespace ealio::io
