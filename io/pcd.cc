#include "io/pcd.h"

#include <fstream>
#include <sstream>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "io/io_error.h"

namespace ealio::io {
namespace {

// PCL's reader crashes on some malformed headers, so the header is checked here first:
// FIELDS with x y z, a POINTS count and a DATA line of a known encoding.
void CheckPcdHeader(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  bool xyz = false, points = false;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string key, value;
    ss >> key;
    if (key.empty() || key[0] == '#') continue;
    if (key == "FIELDS") {
      std::string names = " ";
      while (ss >> value) names += value + " ";
      xyz = names.find(" x ") != std::string::npos && names.find(" y ") != std::string::npos &&
            names.find(" z ") != std::string::npos;
    } else if (key == "POINTS") {
      points = static_cast<bool>(ss >> value);
    } else if (key == "DATA") {
      ss >> value;
      if (xyz && points &&
          (value == "ascii" || value == "binary" || value == "binary_compressed")) {
        return;
      }
      break;
    }
  }
  throw IoError(IoErrorCode::kBadFormat,
                "PCD '" + path + "' has no valid header (FIELDS x y z, POINTS, DATA)");
}

}  // namespace

void WritePcd(const std::string& path, const std::vector<PcdPoint>& points) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  cloud.reserve(points.size());
  for (const PcdPoint& q : points) {
    pcl::PointXYZI p;
    p.x = q.p.x();
    p.y = q.p.y();
    p.z = q.p.z();
    p.intensity = q.intensity;
    cloud.push_back(p);
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  int rc = -1;
  try {
    // PCL refuses an empty cloud; an empty map is still a valid (header-only) file.
    rc = cloud.empty() ? pcl::PCDWriter().writeASCII(path, cloud)
                       : pcl::io::savePCDFileBinary(path, cloud);
  } catch (const std::exception& e) {
    throw IoError(IoErrorCode::kWriteFailed, "cannot write PCD '" + path + "': " + e.what());
  }
  if (rc != 0) throw IoError(IoErrorCode::kWriteFailed, "cannot write PCD '" + path + "'");
}

void WritePcd(const std::string& path, const LidarScan& scan) {
  std::vector<PcdPoint> points;
  points.reserve(scan.points.size());
  for (const LidarPoint& p : scan.points) points.push_back(PcdPoint{p.p_lidar, p.intensity});
  WritePcd(path, points);
}

std::vector<PcdPoint> ReadPcd(const std::string& path) {
  if (!std::ifstream(path))
    throw IoError(IoErrorCode::kFileMissing, "cannot open PCD '" + path + "'");
  CheckPcdHeader(path);
  pcl::PCLPointCloud2 blob;
  int rc = -1;
  try {
    rc = pcl::PCDReader().read(path, blob);
  } catch (const std::exception& e) {
    throw IoError(IoErrorCode::kBadFormat, "PCD '" + path + "' does not parse: " + e.what());
  }
  if (rc != 0) throw IoError(IoErrorCode::kBadFormat, "PCD '" + path + "' does not parse");
  bool has_xyz = false;
  for (const auto& f : blob.fields) has_xyz = has_xyz || f.name == "z";
  if (!has_xyz) throw IoError(IoErrorCode::kBadFormat, "PCD '" + path + "' has no x y z fields");
  std::vector<PcdPoint> points;
  if (blob.width * blob.height == 0) return points;  // PCL's conversion indexes an empty cloud
  pcl::PointCloud<pcl::PointXYZI> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  points.reserve(cloud.size());
  for (const auto& p : cloud) points.push_back(PcdPoint{{p.x, p.y, p.z}, p.intensity});
  return points;
}

}  // namespace ealio::io
