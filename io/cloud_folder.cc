#include "io/cloud_folder.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "io/io_error.h"
#include "io/pcd.h"
#include "io/ply.h"

namespace ealio::io {
namespace {

namespace fs = std::filesystem;

bool IsKittiBin(const std::string& path) { return LowerExtension(path) == ".bin"; }

// A KITTI velodyne scan: float32 x y z reflectance per point, nothing else in the file.
std::vector<PcdPoint> ReadKittiBin(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(IoErrorCode::kFileMissing, path + ": cannot be opened");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  constexpr std::size_t kPointBytes = 4 * sizeof(float);
  if (bytes.size() % kPointBytes != 0) {
    throw IoError(IoErrorCode::kTruncated, path + ": " + std::to_string(bytes.size()) +
                                               " bytes is not a whole number of KITTI points " +
                                               "(16 bytes: x y z reflectance, float32)");
  }
  std::vector<PcdPoint> points(bytes.size() / kPointBytes);
  for (std::size_t i = 0; i < points.size(); ++i) {
    float v[4];
    std::copy_n(bytes.data() + i * kPointBytes, kPointBytes, reinterpret_cast<char*>(v));
    points[i].p = Eigen::Vector3f(v[0], v[1], v[2]);
    points[i].intensity = v[3];
  }
  return points;
}

std::vector<PcdPoint> ReadAnyCloud(const std::string& path) {
  return IsKittiBin(path) ? ReadKittiBin(path) : ReadCloudFile(path);
}

// A time in a file name: "<seconds>.<fraction>", or nanoseconds as an integer of 16 digits
// or more (shorter integers are sequence numbers: "000042").
std::optional<double> StampFromName(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  const std::size_t dot = stem.find('.');
  const bool digits_and_one_dot =
      !stem.empty() && std::count(stem.begin(), stem.end(), '.') <= 1 &&
      std::all_of(stem.begin(), stem.end(), [](char c) { return std::isdigit(c) || c == '.'; });
  if (!digits_and_one_dot || stem.front() == '.' || stem.back() == '.') return std::nullopt;
  if (dot != std::string::npos) return std::strtod(stem.c_str(), nullptr);
  if (stem.size() >= 16) return std::strtod(stem.c_str(), nullptr) * 1e-9;
  return std::nullopt;
}

std::optional<std::string> TimesFile(const std::string& dir) {
  for (const fs::path& p :
       {fs::path(dir) / "times.txt", fs::path(dir).parent_path() / "times.txt"}) {
    if (fs::is_regular_file(p)) return p.string();
  }
  return std::nullopt;
}

std::vector<double> ReadTimes(const std::string& path, std::size_t expected) {
  std::ifstream in(path);
  std::vector<double> times;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream ss(line);
    double t;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!(ss >> t) || !std::isfinite(t)) {
      throw IoError(IoErrorCode::kBadFormat,
                    path + ":" + std::to_string(n) + ": not a stamp (seconds): '" + line + "'");
    }
    times.push_back(t);
  }
  if (times.size() != expected) {
    throw IoError(IoErrorCode::kBadFormat, path + " has " + std::to_string(times.size()) +
                                               " stamps for " + std::to_string(expected) +
                                               " clouds: it must have one line per cloud");
  }
  return times;
}

std::vector<double> CloudStamps(const std::string& dir, const std::vector<std::string>& files) {
  if (const auto times = TimesFile(dir)) return ReadTimes(*times, files.size());
  std::vector<double> stamps;
  for (const std::string& f : files) {
    const std::optional<double> t = StampFromName(f);
    if (!t) {
      throw IoError(IoErrorCode::kBadFormat,
                    f + ": no stamp: the folder has no times.txt and the name is not a time "
                        "(<seconds>.<fraction> or nanoseconds)");
    }
    stamps.push_back(*t);
  }
  return stamps;
}

// The numbers of a CSV or blank-separated line; false if anything else is on it.
bool ParseNumbers(std::string line, std::vector<double>* out) {
  std::replace(line.begin(), line.end(), ',', ' ');
  std::istringstream ss(line);
  out->clear();
  std::string token;
  while (ss >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) return false;
    out->push_back(v);
  }
  return true;
}

std::vector<ImuSample> ReadImuCsv(const std::string& path, double acc_scale) {
  std::ifstream in(path);
  if (!in) throw IoError(IoErrorCode::kFileMissing, path + ": IMU file cannot be opened");
  std::vector<ImuSample> samples;
  std::string line;
  std::vector<double> v;
  bool first = true;
  for (int n = 1; std::getline(in, line); ++n) {
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t\r,") == std::string::npos) continue;
    const bool numbers = ParseNumbers(line, &v);
    if (!numbers && first) {  // a header
      first = false;
      continue;
    }
    first = false;
    if (!numbers || v.size() != 7) {
      throw IoError(IoErrorCode::kBadFormat, path + ":" + std::to_string(n) +
                                                 ": expected 7 numbers (t wx wy wz ax ay az): '" +
                                                 line + "'");
    }
    ImuSample s;
    s.time = v[0];
    s.gyro = Eigen::Vector3d(v[1], v[2], v[3]);
    s.acc = acc_scale * Eigen::Vector3d(v[4], v[5], v[6]);
    samples.push_back(s);
  }
  return samples;
}

}  // namespace

bool IsFolderCloud(const std::string& path) { return IsCloudFile(path) || IsKittiBin(path); }

struct CloudFolderReader::Impl {
  CloudFolderParams params;
  std::vector<std::string> files;
  std::vector<double> stamps;
  std::vector<ImuSample> imu;
  std::size_t next_file = 0;
  std::size_t next_imu = 0;
  std::optional<BagMessage> scan;  // the next scan, read ahead for the merge
  std::optional<double> last_stamp;
  double window_begin = 0.0;
  double window_end = std::numeric_limits<double>::infinity();
  BagStats stats;
  std::vector<std::string> warnings;

  bool InWindow(double t) const { return t >= window_begin && t <= window_end; }
  void Warn(const std::string& w) { warnings.push_back(w); }
  // Reads clouds until one makes a scan; false when none is left.
  bool LoadScan();
  std::optional<LidarScan> ScanOf(const std::string& file, double stamp);
};

std::optional<LidarScan> CloudFolderReader::Impl::ScanOf(const std::string& file, double stamp) {
  std::vector<PcdPoint> cloud;
  try {
    cloud = ReadAnyCloud(file);
  } catch (const IoError& e) {
    ++stats.messages_skipped;
    Warn(std::string(e.what()) + "; cloud skipped");
    return std::nullopt;
  }
  LidarScan scan;
  scan.points.reserve(cloud.size());
  std::uint64_t non_finite = 0;
  bool timed = false;
  for (const PcdPoint& p : cloud) {
    if (!p.p.allFinite()) {
      ++non_finite;
      continue;
    }
    LidarPoint lp;
    lp.p_lidar = p.p;
    lp.intensity = p.intensity;
    timed = timed || std::isfinite(p.time);
    lp.time = stamp + (std::isfinite(p.time) ? p.time : 0.0);
    scan.points.push_back(lp);
  }
  stats.points_dropped_nonfinite += non_finite;
  if (non_finite > 0) {
    Warn(file + ": " + std::to_string(non_finite) + " non-finite points dropped");
  }
  if (scan.points.empty()) {
    ++stats.messages_skipped;
    Warn(file + ": no finite point; cloud skipped");
    return std::nullopt;
  }
  stats.scans_without_point_time += !timed;
  const auto [lo, hi] =
      std::minmax_element(scan.points.begin(), scan.points.end(),
                          [](const LidarPoint& a, const LidarPoint& b) { return a.time < b.time; });
  scan.time_begin = lo->time;
  scan.time_end = hi->time;
  return scan;
}

bool CloudFolderReader::Impl::LoadScan() {
  while (next_file < files.size()) {
    const std::string& file = files[next_file];
    const double stamp = stamps[next_file++];
    if (!InWindow(stamp)) continue;
    if (last_stamp && stamp <= *last_stamp) {
      ++stats.stamps_dropped;
      std::ostringstream ss;
      ss.precision(15);
      ss << file << ": stamp " << stamp << " is not after the previous cloud's (" << *last_stamp
         << "); cloud skipped";
      Warn(ss.str());
      continue;
    }
    std::optional<LidarScan> s = ScanOf(file, stamp);
    if (!s) continue;
    last_stamp = stamp;
    BagMessage msg;
    msg.kind = BagMessageKind::kLidar;
    msg.topic = params.lidar_topic;
    msg.stamp = stamp;
    msg.scan = std::move(*s);
    scan = std::move(msg);
    return true;
  }
  return false;
}

CloudFolderReader::CloudFolderReader(const std::string& dir, const CloudFolderParams& params)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.params = params;
  if (!fs::is_directory(dir)) throw IoError(IoErrorCode::kFileMissing, dir + ": not a folder");
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && IsFolderCloud(e.path().string())) m.files.push_back(e.path());
  }
  std::sort(m.files.begin(), m.files.end());
  if (m.files.empty()) {
    throw IoError(IoErrorCode::kFileMissing, dir + ": no .pcd, .ply or .bin cloud in the folder");
  }
  m.stamps = CloudStamps(dir, m.files);
  if (!params.imu_csv.empty()) m.imu = ReadImuCsv(params.imu_csv, params.imu_acc_scale);
  double first = *std::min_element(m.stamps.begin(), m.stamps.end());
  if (!m.imu.empty()) first = std::min(first, m.imu.front().time);
  m.window_begin = first + params.start;
  if (params.duration > 0) m.window_end = m.window_begin + params.duration;
}

CloudFolderReader::~CloudFolderReader() = default;

bool CloudFolderReader::Next(BagMessage* msg) {
  Impl& m = *impl_;
  if (!m.scan) m.LoadScan();
  while (m.next_imu < m.imu.size() && m.imu[m.next_imu].time < m.window_begin) ++m.next_imu;
  const bool imu_left = m.next_imu < m.imu.size() && m.imu[m.next_imu].time <= m.window_end;
  if (imu_left && (!m.scan || m.imu[m.next_imu].time <= m.scan->scan.time_end)) {
    msg->kind = BagMessageKind::kImu;
    msg->topic = m.params.imu_csv;
    msg->imu = m.imu[m.next_imu++];
    msg->stamp = msg->imu.time;
    ++m.stats.imu;
    return true;
  }
  if (!m.scan) return false;
  *msg = std::move(*m.scan);
  m.scan.reset();
  ++m.stats.scans;
  m.stats.points += msg->scan.points.size();
  return true;
}

const BagStats& CloudFolderReader::stats() const { return impl_->stats; }
const std::vector<std::string>& CloudFolderReader::warnings() const { return impl_->warnings; }
const std::vector<std::string>& CloudFolderReader::files() const { return impl_->files; }

}  // namespace ealio::io
