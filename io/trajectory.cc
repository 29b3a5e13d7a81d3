#include "io/trajectory.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "io/io_error.h"

namespace ealio::io {
namespace {

std::ifstream OpenForReading(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {  // opens, and reads as an empty file
    throw IoError(IoErrorCode::kFileMissing, "'" + path + "' is a directory, not a trajectory");
  }
  std::ifstream in(path);
  if (!in) throw IoError(IoErrorCode::kFileMissing, "cannot open '" + path + "' for reading");
  return in;
}

std::ofstream OpenForWriting(const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw IoError(IoErrorCode::kWriteFailed, "cannot open '" + path + "' for writing");
  return out;
}

bool IsBlankOrComment(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

// Parses exactly `n` finite numbers from `line`, or throws kBadFormat naming path:line_no.
std::vector<double> ParseNumbers(const std::string& line, size_t n, const std::string& path,
                                 int line_no) {
  std::istringstream ss(line);
  std::vector<double> values;
  std::string token;
  while (ss >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(v)) {
      throw IoError(IoErrorCode::kBadFormat, path + ":" + std::to_string(line_no) +
                                                 ": not a finite number: '" + token + "'");
    }
    values.push_back(v);
  }
  if (values.size() != n) {
    throw IoError(IoErrorCode::kBadFormat, path + ":" + std::to_string(line_no) + ": expected " +
                                               std::to_string(n) + " numbers, found " +
                                               std::to_string(values.size()));
  }
  return values;
}

void CheckStream(const std::ostream& out, const std::string& path) {
  if (!out) throw IoError(IoErrorCode::kWriteFailed, "write to '" + path + "' failed");
}

}  // namespace

std::string FormatTumLine(const StampedPose& pose) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f", pose.time, pose.p.x(),
                pose.p.y(), pose.p.z(), pose.q.x(), pose.q.y(), pose.q.z(), pose.q.w());
  return buf;
}

std::vector<StampedPose> ReadTum(const std::string& path) {
  std::ifstream in = OpenForReading(path);
  std::vector<StampedPose> poses;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (IsBlankOrComment(line)) continue;
    const std::vector<double> v = ParseNumbers(line, 8, path, line_no);
    StampedPose pose;
    pose.time = v[0];
    pose.p = Eigen::Vector3d(v[1], v[2], v[3]);
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // file order x y z w
    if (q.norm() < 1e-6) {
      throw IoError(IoErrorCode::kBadFormat,
                    path + ":" + std::to_string(line_no) + ": zero quaternion");
    }
    pose.q = q.normalized();
    poses.push_back(pose);
  }
  return poses;
}

void WriteTum(const std::string& path, const std::vector<StampedPose>& poses) {
  std::ofstream out = OpenForWriting(path);
  for (const StampedPose& pose : poses) out << FormatTumLine(pose) << '\n';
  out.flush();
  CheckStream(out, path);
}

namespace {

// A pose from the 12 numbers of a row-major [R | t].
StampedPose PoseFrom3x4(const double* v, double time, const std::string& path, int line_no) {
  Eigen::Matrix3d r;
  r << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
  // A rotation must be orthonormal up to the file's printed precision.
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-3 || r.determinant() < 0) {
    throw IoError(IoErrorCode::kBadFormat,
                  path + ":" + std::to_string(line_no) + ": not a rotation matrix");
  }
  StampedPose pose;
  pose.time = time;
  pose.q = Eigen::Quaterniond(r).normalized();
  pose.p = Eigen::Vector3d(v[3], v[7], v[11]);
  return pose;
}

// The rows of a 3x4 pose file with `leading` numbers before the matrix; `time_column` of them
// is the time (-1: the pose's index).
std::vector<StampedPose> Read3x4Rows(const std::string& path, size_t leading, int time_column) {
  std::ifstream in = OpenForReading(path);
  std::vector<StampedPose> poses;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (IsBlankOrComment(line)) continue;
    const std::vector<double> v = ParseNumbers(line, 12 + leading, path, line_no);
    const double time = time_column < 0 ? static_cast<double>(poses.size()) : v[time_column];
    poses.push_back(PoseFrom3x4(v.data() + leading, time, path, line_no));
  }
  return poses;
}

// The count of numbers on the first line that is neither blank nor a comment; 0 if none.
size_t FirstRowWidth(const std::string& path) {
  std::ifstream in = OpenForReading(path);
  std::string line;
  while (std::getline(in, line)) {
    if (IsBlankOrComment(line)) continue;
    std::istringstream ss(line);
    size_t n = 0;
    for (std::string token; ss >> token;) ++n;
    return n;
  }
  return 0;
}

}  // namespace

std::vector<StampedPose> ReadKitti(const std::string& path) { return Read3x4Rows(path, 0, -1); }

std::vector<StampedPose> ReadIndexedPoses(const std::string& path) {
  return Read3x4Rows(path, 2, 1);
}

std::vector<StampedPose> ReadPoseFile(const std::string& path) {
  switch (FirstRowWidth(path)) {
    case 8:
      return ReadTum(path);
    case 12:
      return ReadKitti(path);
    case 14:
      return ReadIndexedPoses(path);
    default:
      throw IoError(IoErrorCode::kBadFormat,
                    path +
                        ": not a pose file (TUM has 8 numbers a line, KITTI 12, "
                        "'index time 3x4' 14)");
  }
}

void WriteKitti(const std::string& path, const std::vector<StampedPose>& poses) {
  std::ofstream out = OpenForWriting(path);
  char buf[512];
  for (const StampedPose& pose : poses) {
    const Eigen::Matrix3d r = pose.q.normalized().toRotationMatrix();
    std::snprintf(buf, sizeof(buf), "%.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e\n",
                  r(0, 0), r(0, 1), r(0, 2), pose.p.x(), r(1, 0), r(1, 1), r(1, 2), pose.p.y(),
                  r(2, 0), r(2, 1), r(2, 2), pose.p.z());
    out << buf;
  }
  out.flush();
  CheckStream(out, path);
}

TumWriter::TumWriter(const std::string& path) : path_(path), out_(OpenForWriting(path)) {}

void TumWriter::Append(const StampedPose& pose) {
  out_ << FormatTumLine(pose) << '\n';
  out_.flush();  // a killed run keeps every line written so far
  CheckStream(out_, path_);
}

}  // namespace ealio::io
