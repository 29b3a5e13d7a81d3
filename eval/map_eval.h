// Map accuracy: how far each map point lies from the true surfaces, summarised overall and per
// insertion time, so that the points far from every surface ("ghosts") can be traced to the
// scans that put them into the map. The distances come from the caller (the simulator knows
// the surfaces: sim/surface_distance.h); eval/ sees only numbers.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ealio::eval {

struct MapEvalParams {
  double near = 0.10;        // m: a point beyond this is off its surface
  double far = 0.30;         // m: a point beyond this is a ghost
  double bin_seconds = 1.0;  // width of the insertion-time bins, s
};

struct MapDistanceStats {
  std::size_t count = 0;
  double mean = 0.0, median = 0.0, p95 = 0.0, max = 0.0;  // m
  double beyond_near = 0.0;  // fraction of the points farther than MapEvalParams::near
  double beyond_far = 0.0;   // ... than MapEvalParams::far
};

// One row of scans.csv (lio::RunWriter): what the map update did with the scan.
struct ScanFlags {
  double time = 0.0;
  double s_deg = 0.0;  // NaN for a scan without an assessment (IMU only)
  bool gated = false;
  bool inserted = false;
};

struct MapTimeBin {
  double t_begin = 0.0, t_end = 0.0;  // [t_begin, t_end), absolute seconds
  MapDistanceStats stats;
  std::vector<ScanFlags> scans;  // the scans.csv rows in the bin, if given
};

struct MapEvalResult {
  MapEvalParams params;
  MapDistanceStats overall;
  std::vector<MapTimeBin> bins;  // the bins holding points, in time order
  std::size_t untimed = 0;       // points without an insertion time (in overall only)
};

// The distance of every point, in order.
std::vector<double> MapDistances(const std::vector<Eigen::Vector3d>& points,
                                 const std::function<double(const Eigen::Vector3d&)>& distance);

// Throws EvalError(kEmptyTrajectory) on no distances, kBadPose on a negative or non-finite one,
// kBadParameter on sizes that differ or bad params. `times` may hold NaN (untimed points).
MapDistanceStats ComputeMapStats(const std::vector<double>& distances, const MapEvalParams& params);
MapEvalResult EvaluateMap(const std::vector<double>& distances, const std::vector<double>& times,
                          const MapEvalParams& params = MapEvalParams(),
                          const std::vector<ScanFlags>& scans = {});

// Reads the time, s_deg, gated and inserted columns of a scans.csv. Throws io::IoError
// (kFileMissing, or kBadFormat naming the file, line and column).
std::vector<ScanFlags> ReadScanFlags(const std::string& path);

// map_eval.json: sources, params, overall, per-bin figures (and their scans). Throws
// EvalError(kWriteFailed).
struct MapEvalSources {
  std::string map, scene, trajectory;  // files
  std::string align;                   // how the map was placed in the scene's world
};
void WriteMapEvalJson(const std::string& path, const MapEvalResult& result,
                      const MapEvalSources& sources);
// The overall figures and the worst bins as a text table.
std::string FormatMapTable(const MapEvalResult& result);

}  // namespace ealio::eval
