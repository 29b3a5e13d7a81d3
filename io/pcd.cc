#include "io/pcd.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include <pcl/console/print.h>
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

// PCL prints its own lines (a bad file; "no data" for an empty map, which is still written):
// while one of these is alive it prints nothing, so the error thrown here is the one message.
class QuietPcl {
 public:
  QuietPcl() : level_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(level_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL level_;
};

// x y z intensity as float32 and time as float64, packed: 24 bytes a point.
pcl::PCLPointCloud2 CloudWithTime(const std::vector<PcdPoint>& points) {
  pcl::PCLPointCloud2 blob;
  const char* names[] = {"x", "y", "z", "intensity", "time"};
  for (std::uint32_t k = 0; k < 5; ++k) {
    pcl::PCLPointField f;
    f.name = names[k];
    f.offset = 4 * k;
    f.datatype = k < 4 ? pcl::PCLPointField::FLOAT32 : pcl::PCLPointField::FLOAT64;
    f.count = 1;
    blob.fields.push_back(f);
  }
  blob.point_step = 24;
  blob.width = static_cast<std::uint32_t>(points.size());
  blob.height = 1;
  blob.row_step = blob.point_step * blob.width;
  blob.is_dense = true;
  blob.data.resize(static_cast<std::size_t>(blob.row_step));
  std::uint8_t* out = blob.data.data();
  for (const PcdPoint& q : points) {
    const float xyzi[4] = {q.p.x(), q.p.y(), q.p.z(), q.intensity};
    std::memcpy(out, xyzi, sizeof(xyzi));
    std::memcpy(out + 16, &q.time, sizeof(double));
    out += blob.point_step;
  }
  return blob;
}

// The `time` field of a read cloud, if it has one of 1 float32 or float64.
void ReadTimes(const pcl::PCLPointCloud2& blob, std::vector<PcdPoint>* points) {
  for (const pcl::PCLPointField& f : blob.fields) {
    if (f.name != "time" || f.count != 1) continue;
    if (f.datatype != pcl::PCLPointField::FLOAT32 && f.datatype != pcl::PCLPointField::FLOAT64) {
      continue;
    }
    for (std::size_t k = 0; k < points->size(); ++k) {
      const std::uint8_t* at = blob.data.data() + k * blob.point_step + f.offset;
      if (f.datatype == pcl::PCLPointField::FLOAT64) {
        std::memcpy(&(*points)[k].time, at, sizeof(double));
      } else {
        float t;
        std::memcpy(&t, at, sizeof(float));
        (*points)[k].time = t;
      }
    }
  }
}

}  // namespace

void WritePcd(const std::string& path, const std::vector<PcdPoint>& points, bool with_time) {
  if (with_time && !points.empty()) {
    int rc = -1;
    try {
      const QuietPcl quiet;
      rc = pcl::PCDWriter().writeBinary(path, CloudWithTime(points));
    } catch (const std::exception& e) {
      throw IoError(IoErrorCode::kWriteFailed, "cannot write PCD '" + path + "': " + e.what());
    }
    if (rc != 0) throw IoError(IoErrorCode::kWriteFailed, "cannot write PCD '" + path + "'");
    return;
  }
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
    const QuietPcl quiet;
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
    const QuietPcl quiet;
    rc = pcl::PCDReader().read(path, blob);
  } catch (const std::exception& e) {
    throw IoError(IoErrorCode::kBadFormat, "PCD '" + path + "' does not parse: " + e.what());
  }
  if (rc != 0) {
    throw IoError(IoErrorCode::kBadFormat,
                  "PCD '" + path + "' does not parse (truncated or corrupt data)");
  }
  bool has_xyz = false;
  for (const auto& f : blob.fields) has_xyz = has_xyz || f.name == "z";
  if (!has_xyz) throw IoError(IoErrorCode::kBadFormat, "PCD '" + path + "' has no x y z fields");
  std::vector<PcdPoint> points;
  if (blob.width * blob.height == 0) return points;  // PCL's conversion indexes an empty cloud
  pcl::PointCloud<pcl::PointXYZI> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  points.reserve(cloud.size());
  for (const auto& p : cloud) points.push_back(PcdPoint{{p.x, p.y, p.z}, p.intensity});
  if (blob.data.size() >= static_cast<std::size_t>(blob.point_step) * points.size()) {
    ReadTimes(blob, &points);
  }
  return points;
}

}  // namespace ealio::io
