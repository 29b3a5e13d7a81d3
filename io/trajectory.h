// Trajectory files: TUM (evo-compatible "t tx ty tz qx qy qz qw") and KITTI (3x4 row-major
// [R | t] per line, no times). Errors throw IoError naming the file and the line.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "core/types.h"

namespace ealio::io {

// Reads a TUM file. Blank lines and lines starting with '#' are skipped; quaternions are
// normalised. Throws IoError(kFileMissing) or IoError(kBadFormat) with "path:line".
std::vector<StampedPose> ReadTum(const std::string& path);

// Writes (truncates) a TUM file. Throws IoError(kWriteFailed).
void WriteTum(const std::string& path, const std::vector<StampedPose>& poses);

// Reads a KITTI pose file; KITTI has no times, so pose i gets time = i.
std::vector<StampedPose> ReadKitti(const std::string& path);

// Reads "index time r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz" lines (a stamped KITTI
// layout, as BALM's benchmark poses); the index is not checked.
std::vector<StampedPose> ReadIndexedPoses(const std::string& path);

// Any of the three above, told apart by the numbers on the first line (8, 12 or 14). Throws
// IoError(kBadFormat) for another count or an empty file.
std::vector<StampedPose> ReadPoseFile(const std::string& path);

// Writes a KITTI pose file (times are dropped). Throws IoError(kWriteFailed).
void WriteKitti(const std::string& path, const std::vector<StampedPose>& poses);

// Formats one pose as a TUM line (no newline), with enough digits to round-trip times of
// epoch scale to the nanosecond.
std::string FormatTumLine(const StampedPose& pose);

// Appends poses to a TUM file as a run produces them. Every line is flushed, so a run that
// is killed keeps every pose it wrote.
class TumWriter {
 public:
  // Creates (truncates) `path`. Throws IoError(kWriteFailed).
  explicit TumWriter(const std::string& path);
  void Append(const StampedPose& pose);  // throws IoError(kWriteFailed)
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace ealio::io
