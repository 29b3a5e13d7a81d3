// ealio_scan_degeneracy: the degeneracy scores of a recorded scan sequence at given poses, for
// recordings with poses but no IMU (real scans whose scores the gate's threshold must be read
// against). Each scan is prepared as ealio_run prepares it, matched against the map of its
// predecessors at its own pose, scored (kappa_r, kappa_t, s_deg, ...) and then inserted.
//
//   ealio_scan_degeneracy --clouds DIR --poses FILE --config C --out DIR [--mode full]
//                         [--fov_deg 360]
//
// DIR holds one PCD or PLY file per scan (x y z in the LiDAR frame, motion-corrected), taken in
// file-name order; FILE gives one pose per scan in that order (T_world_lidar; TUM, KITTI or "index
// time 3x4" lines). Writes <out>/scan_degeneracy.csv (a row per scan) and <out>/summary.json (the
// scores' distribution) and prints the summary. Exits 1 with one message on bad input (a missing or
// corrupt cloud or pose file, counts that differ), 2 on bad arguments or config.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "apps/flags.h"
#include "degeneracy/map_update_policy.h"
#include "degeneracy/scan_report.h"
#include "eval/json_text.h"
#include "io/io_error.h"
#include "io/pcd.h"
#include "io/ply.h"
#include "io/trajectory.h"
#include "lio/config.h"
#include "lio/pose_degeneracy.h"

DEFINE_string(clouds, "", "folder of the scans' PCD or PLY files, taken in file-name order");
DEFINE_string(poses, "", "one T_world_lidar per scan: TUM, KITTI or 'index time 3x4' lines");
DEFINE_string(config, "", "YAML configuration (config/*.yaml): preprocessing, map, scores");
DEFINE_string(mode, "full", "baseline, angle or full: which residuals the Hessian holds");
DEFINE_string(out, "", "output folder for scan_degeneracy.csv and summary.json (created)");
DEFINE_double(fov_deg, 360.0,
              "keep the points within this horizontal field of view about the LiDAR's x axis "
              "(70.4: a Livox Avia's), to tell the sensor's view from the scene's geometry");

namespace {

namespace fs = std::filesystem;
namespace io = ealio::io;
namespace lio = ealio::lio;
namespace degeneracy = ealio::degeneracy;
namespace eval = ealio::eval;

constexpr int kExitInputError = 1;
constexpr int kExitUsageError = 2;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<std::string> CloudFiles(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError("--clouds '" + dir + "' is not a folder");
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && io::IsCloudFile(e.path().string())) {
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError("--clouds '" + dir + "' holds no .pcd or .ply file");
  return files;
}

// The cloud's points within the horizontal field of view `fov_deg` centred on +x.
std::vector<Eigen::Vector3d> ReadPoints(const std::string& path, double fov_deg) {
  const double half = 0.5 * fov_deg * M_PI / 180.0;
  std::vector<Eigen::Vector3d> points;
  for (const io::PcdPoint& p : io::ReadCloudFile(path)) {
    if (fov_deg < 360.0 && std::abs(std::atan2(p.p.y(), p.p.x())) > half) continue;
    points.push_back(p.p.cast<double>());
  }
  return points;
}

// p5 / median / p95 / max (nearest rank) as JSON; an unconstrained block's infinite kappa is
// null, as in the other JSON files the tools write.
std::string Distribution(std::vector<double> v) {
  if (v.empty()) return "null";
  std::sort(v.begin(), v.end());
  const auto num = [&v](double q) {
    const auto i = static_cast<size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
    return eval::JsonNumber(v[i], 6);
  };
  return "{\"p5\": " + num(0.05) + ", \"median\": " + num(0.5) + ", \"p95\": " + num(0.95) +
         ", \"max\": " + num(1.0) + "}";
}

struct Summary {
  int scans = 0;
  int assessed = 0;
  int kappa_above_100 = 0;
  int gated = 0;  // scans the configured gate would refuse
  std::vector<double> kappa_r, kappa_t, s_deg;

  void Add(const lio::PoseDegeneracyResult& r, bool gated_scan) {
    ++scans;
    if (!r.assessed) return;
    ++assessed;
    const degeneracy::DegeneracyAssessment& a = r.assessment;
    kappa_r.push_back(a.rotation.kappa);
    kappa_t.push_back(a.translation.kappa);
    s_deg.push_back(a.s_deg);
    kappa_above_100 += a.rotation.kappa > 100.0 || a.translation.kappa > 100.0;
    gated += gated_scan;
  }

  std::string Json(const std::string& config, const std::string& mode, double fov_deg) const {
    std::ostringstream j;
    j << "{\n  \"config\": " << eval::JsonQuote(config)
      << ",\n  \"mode\": " << eval::JsonQuote(mode) << ",\n"
      << "  \"fov_deg\": " << fov_deg << ",\n"
      << "  \"scans\": " << scans << ",\n  \"assessed\": " << assessed << ",\n"
      << "  \"kappa_above_100\": " << kappa_above_100 << ",\n  \"gated\": " << gated << ",\n"
      << "  \"kappa_r\": " << Distribution(kappa_r) << ",\n"
      << "  \"kappa_t\": " << Distribution(kappa_t) << ",\n"
      << "  \"s_deg\": " << Distribution(s_deg) << "\n}\n";
    return j.str();
  }
};

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  out.flush();
  if (!out)
    throw io::IoError(io::IoErrorCode::kWriteFailed, "cannot write '" + path.string() + "'");
}

int Run() {
  if (FLAGS_clouds.empty() || FLAGS_poses.empty() || FLAGS_config.empty() || FLAGS_out.empty()) {
    throw UsageError("--clouds, --poses, --config and --out are required");
  }
  if (!(FLAGS_fov_deg > 0.0 && FLAGS_fov_deg <= 360.0)) {
    throw UsageError("--fov_deg must be in (0, 360]");
  }
  lio::Config config = lio::LoadConfig(FLAGS_config);
  lio::ApplyMode(lio::ParseMode(FLAGS_mode), &config.odometry);
  const std::vector<std::string> clouds = CloudFiles(FLAGS_clouds);
  const std::vector<ealio::StampedPose> poses = io::ReadPoseFile(FLAGS_poses);
  if (poses.size() != clouds.size()) {
    throw InputError(FLAGS_poses + " holds " + std::to_string(poses.size()) + " poses for " +
                     std::to_string(clouds.size()) + " clouds in " + FLAGS_clouds);
  }
  lio::PoseDegeneracy scorer(config.odometry);
  const degeneracy::MapUpdatePolicy gate(config.odometry.map_update);
  fs::create_directories(FLAGS_out);
  std::ostringstream csv;
  csv << "index,time,points_downsampled,point_to_plane,angle,gicp,assessed,"
      << degeneracy::ScanReportCsvHeader() << "\n";
  Summary summary;
  for (size_t i = 0; i < clouds.size(); ++i) {
    const lio::PoseDegeneracyResult r =
        scorer.Add(poses[i].time, ReadPoints(clouds[i], FLAGS_fov_deg), poses[i].Transform());
    const bool gated = r.assessed && !gate.FrameAccepted(r.assessment);
    summary.Add(r, gated);
    char head[160];
    std::snprintf(head, sizeof(head), "%zu,%.9f,%d,%d,%d,%d,%d,", i, r.time, r.points_downsampled,
                  r.point_to_plane, r.angle, r.gicp, r.assessed ? 1 : 0);
    csv << head << degeneracy::ScanReportCsvRow(degeneracy::MakeScanReport(r.assessment, gated))
        << "\n";
  }
  WriteFile(fs::path(FLAGS_out) / "scan_degeneracy.csv", csv.str());
  const std::string json = summary.Json(FLAGS_config, FLAGS_mode, FLAGS_fov_deg);
  WriteFile(fs::path(FLAGS_out) / "summary.json", json);
  std::cout << json;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ealio::apps::ParseFlags(
      &argc, &argv,
      "degeneracy scores of a scan sequence at given poses\n"
      "  ealio_scan_degeneracy --clouds DIR --poses FILE --config C --out DIR [--mode full]",
      __FILE__);
  try {
    return Run();
  } catch (const UsageError& e) {
    std::cerr << "ealio_scan_degeneracy: " << e.what() << " (see --help)\n";
    return kExitUsageError;
  } catch (const lio::ConfigError& e) {
    std::cerr << "ealio_scan_degeneracy: " << e.what() << "\n";
    return kExitUsageError;
  } catch (const io::IoError& e) {
    std::cerr << "ealio_scan_degeneracy: " << io::ToString(e.code()) << ": " << e.what() << "\n";
  } catch (const InputError& e) {
    std::cerr << "ealio_scan_degeneracy: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "ealio_scan_degeneracy: " << e.what() << "\n";
  }
  return kExitInputError;
}
