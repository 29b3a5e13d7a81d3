// A folder of point clouds as a LiDAR stream: PCD (ascii, binary, binary_compressed) and PLY
// files, or KITTI velodyne `.bin` files (x y z reflectance, float32), one scan a file in name
// order, with an optional IMU from a CSV file. For recordings exported from another tool, and
// for scans without an IMU (lio's LiDAR-only mode).
//
// Stamps, seconds, one per cloud:
//   - `times.txt` in the folder or its parent (KITTI's layout: sequences/NN/times.txt beside
//     velodyne/), the first number of each line, one line per cloud in name order; or
//   - the file names: `<seconds>.<fraction>` (pcl_ros' bag_to_pcd) or an integer of at least 16
//     digits, nanoseconds.
// A cloud's `time` field (PCD), when present, is each point's time in seconds after its stamp;
// without it every point is taken at the stamp (a deskewed cloud).
//
// IMU CSV: one sample a line, `t wx wy wz ax ay az` (s, rad/s, the accelerometer in the unit the
// config names), separated by commas or blanks; `#` starts a comment; a first line that is not
// numbers is a header.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/measurement_reader.h"

namespace ealio::io {

struct CloudFolderParams {
  std::string imu_csv;                 // empty: no IMU
  double imu_acc_scale = 1.0;          // kStandardGravity for an IMU reporting g
  double start = 0.0;                  // s after the first stamp (scan or IMU)
  double duration = 0.0;               // s; <= 0: to the end
  std::string lidar_topic = "clouds";  // the topic name the scans are reported under
};

// Whether `path` names a file CloudFolderReader reads as a cloud: .pcd, .ply or .bin.
bool IsFolderCloud(const std::string& path);

class CloudFolderReader final : public MeasurementReader {
 public:
  // Lists the folder and reads the stamps (and the IMU CSV). Throws IoError: kFileMissing (no
  // such folder, no cloud in it, no IMU file), kBadFormat (a times.txt with another count of
  // stamps than clouds or a line that is not a number, a cloud without a stamp, an IMU line
  // that does not parse), naming the file and line.
  CloudFolderReader(const std::string& dir, const CloudFolderParams& params);
  ~CloudFolderReader() override;
  CloudFolderReader(const CloudFolderReader&) = delete;
  CloudFolderReader& operator=(const CloudFolderReader&) = delete;

  // IMU samples and scans merged in time order (a scan at its last point's time). A cloud that
  // cannot be read, holds no finite point or is stamped at or before the previous one is
  // skipped with a warning naming it; non-finite points are dropped, counted per file.
  bool Next(BagMessage* msg) override;
  const BagStats& stats() const override;
  const std::vector<std::string>& warnings() const override;
  // The clouds, in the order they are read.
  const std::vector<std::string>& files() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ealio::io
