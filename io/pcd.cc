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

struct PcdStreamWriter::Impl {
  std::string path;
  std::ofstream out;
  std::size_t expected = 0;
  std::size_t written = 0;
  std::vector<char> buffer;  // whole points, written in blocks

  void Flush() {
    out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    buffer.clear();
    if (!out) throw IoError(IoErrorCode::kWriteFailed, "cannot write PCD '" + path + "'");
  }
};

namespace {

constexpr std::size_t kPointBytes = 24;  // x y z intensity float32, time float64
constexpr std::size_t kBufferBytes = kPointBytes << 14;

// The header PCL writes for the same fields, so the file reads as any binary PCD.
std::string TimedPcdHeader(std::size_t num_points) {
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
    << "FIELDS x y z intensity time\nSIZE 4 4 4 4 8\nTYPE F F F F F\nCOUNT 1 1 1 1 1\n"
    << "WIDTH " << num_points << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << num_points
    << "\nDATA binary\n";
  return h.str();
}

}  // namespace

PcdStreamWriter::PcdStreamWriter(const std::string& path, std::size_t num_points)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->expected = num_points;
  impl_->out.open(path, std::ios::binary | std::ios::trunc);
  if (!impl_->out) throw IoError(IoErrorCode::kWriteFailed, "cannot create PCD '" + path + "'");
  impl_->buffer.reserve(kBufferBytes);
  const std::string header = TimedPcdHeader(num_points);
  impl_->buffer.assign(header.begin(), header.end());
}

PcdStreamWriter::~PcdStreamWriter() = default;

void PcdStreamWriter::Add(const PcdPoint& point) {
  const float xyzi[4] = {point.p.x(), point.p.y(), point.p.z(), point.intensity};
  char bytes[kPointBytes];
  std::memcpy(bytes, xyzi, sizeof(xyzi));
  std::memcpy(bytes + sizeof(xyzi), &point.time, sizeof(double));
  impl_->buffer.insert(impl_->buffer.end(), bytes, bytes + kPointBytes);
  ++impl_->written;
  if (impl_->buffer.size() >= kBufferBytes) impl_->Flush();
}

void PcdStreamWriter::Close() {
  if (impl_->written != impl_->expected) {
    throw IoError(IoErrorCode::kWriteFailed,
                  "PCD '" + impl_->path + "': " + std::to_string(impl_->written) +
                      " points written, " + std::to_string(impl_->expected) + " announced");
  }
  impl_->Flush();
  impl_->out.close();
  if (!impl_->out)
    throw IoError(IoErrorCode::kWriteFailed, "cannot write PCD '" + impl_->path + "'");
}

void WritePcd(const std::string& path, const std::vector<PcdPoint>& points, bool with_time) {
  if (with_time && !points.empty()) {
    PcdStreamWriter writer(path, points.size());
    for (const PcdPoint& q : points) writer.Add(q);
    writer.Close();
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
