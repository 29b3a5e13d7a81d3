// ealio_map_eval: the accuracy of a run's map against the true surfaces of the simulated
// scene it was built in: for every map point the distance to the nearest surface, overall and
// per insertion time (map.pcd's `time` field), with the gating of the scans of each time bin.
//
//   ealio_map_eval --map run/map.pcd --sequence seq_dir [--scans run/scans.csv] --out run
//
// The map is in the odometry's world frame (the IMU at the start); it is moved into the
// simulator's world by the alignment of the run's trajectory (IMU frame, ealio_run's default
// --frame imu) to the sequence's ground truth, by default the origin alignment run_suite.py
// scores the APE with: the map then carries the drift since the start, as a user sees it.
//
// Writes <out>/map_eval.json and (with --write_points, the default) <out>/map_distance.pcd,
// the aligned map points with their distance as intensity, for scripts/plot_map_eval.py. Exits 1
// with one message naming the cause on bad input (missing, empty or corrupt map; a sequence folder
// without meta.yaml or scene; a malformed scans.csv).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "apps/flags.h"
#include "eval/alignment.h"
#include "eval/association.h"
#include "eval/eval_error.h"
#include "eval/map_eval.h"
#include "eval/validate.h"
#include "io/io_error.h"
#include "io/pcd.h"
#include "io/trajectory.h"
#include "sim/scene_loader.h"
#include "sim/sim_error.h"
#include "sim/surface_distance.h"

DEFINE_string(map, "", "the run's map.pcd");
DEFINE_string(sequence, "", "the simulated sequence folder (its meta.yaml names the scene)");
DEFINE_string(trajectory, "",
              "the run's trajectory.tum (IMU frame), aligned to the sequence's ground truth to "
              "place the map; default: trajectory.tum beside --map");
DEFINE_string(align, "origin", "alignment of the trajectory: origin, se3, none (map as it is)");
DEFINE_string(scans, "", "the run's scans.csv: adds each time bin's scans (s_deg, gated)");
DEFINE_string(out, "", "output folder for map_eval.json and map_distance.pcd (created)");
DEFINE_double(near, 0.10, "distance beyond which a point is off its surface, m");
DEFINE_double(far, 0.30, "distance beyond which a point is a ghost, m");
DEFINE_double(bin_seconds, 1.0, "width of the insertion-time bins, s");
DEFINE_double(max_distance, 5.0, "distances are exact up to this and capped at it, m");
DEFINE_bool(write_points, true, "write map_distance.pcd (x y z, intensity = distance, time)");

namespace {

namespace eval = ealio::eval;
namespace io = ealio::io;
namespace sim = ealio::sim;
namespace fs = std::filesystem;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Input that is there but unusable (an empty map, a sequence folder without its scene).
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The top-level `key: value` of the simulator's meta.yaml (written by sim::GenerateSequence).
std::string MetaValue(const std::string& meta, const std::string& key) {
  std::ifstream in(meta);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) != 0) continue;
    std::string value = line.substr(key.size() + 1);
    value.erase(0, value.find_first_not_of(' '));
    value.erase(value.find_last_not_of(" \r") + 1);
    return value;
  }
  return "";
}

// The sequence's scene: its recorded file if it still exists, else its name in the config
// folder; the layout seed must be the one the sequence was simulated with.
sim::SceneSpec LoadSequenceScene(const std::string& dir) {
  const std::string meta = (fs::path(dir) / "meta.yaml").string();
  if (!fs::exists(meta)) {
    throw InputError(meta + " does not exist: --sequence must be an ealio_sim output folder");
  }
  const std::string name = MetaValue(meta, "scene"), file = MetaValue(meta, "scene_file");
  if (name.empty() && file.empty()) throw InputError(meta + ": names no scene (key 'scene')");
  const sim::SceneSpec scene = sim::LoadSceneFile(
      !file.empty() && fs::exists(file) ? file
                                        : sim::ResolveSceneFile(name, sim::DefaultConfigDir()));
  const std::string seed = MetaValue(meta, "scene_seed");
  if (!seed.empty() && seed != std::to_string(scene.seed)) {
    throw InputError(meta + ": scene_seed " + seed + " but " + scene.file + " has seed " +
                     std::to_string(scene.seed) + " (the scene changed since the simulation)");
  }
  return scene;
}

std::string TrajectoryPath() {
  if (!FLAGS_trajectory.empty()) return FLAGS_trajectory;
  return (fs::path(FLAGS_map).parent_path() / "trajectory.tum").string();
}

// The transform from the odometry's world to the simulator's: the alignment of the run's
// trajectory onto the ground truth.
eval::Sim3 MapAlignment(const std::string& sequence_dir) {
  const eval::AlignMode mode = eval::ParseAlignMode(FLAGS_align);
  if (mode == eval::AlignMode::kNone) return eval::Sim3();
  if (mode == eval::AlignMode::kSim3) throw UsageError("--align sim3 would scale the map");
  const std::string est_path = TrajectoryPath();
  const std::string ref_path = (fs::path(sequence_dir) / "ground_truth.tum").string();
  const std::vector<ealio::StampedPose> est = io::ReadTum(est_path);
  const std::vector<ealio::StampedPose> ref = io::ReadTum(ref_path);
  eval::ValidateTrajectory(est, est_path);
  eval::ValidateTrajectory(ref, ref_path);
  const eval::Association a = eval::Associate(est, ref);
  return eval::ComputeAlignment(a.est, a.ref, mode);
}

int Run() {
  if (FLAGS_map.empty()) throw UsageError("--map is required");
  if (FLAGS_sequence.empty()) throw UsageError("--sequence is required");
  if (FLAGS_out.empty()) throw UsageError("--out is required");
  eval::MapEvalParams params;
  params.near = FLAGS_near;
  params.far = FLAGS_far;
  params.bin_seconds = FLAGS_bin_seconds;

  const std::vector<io::PcdPoint> map = io::ReadPcd(FLAGS_map);
  if (map.empty()) throw InputError(FLAGS_map + " has no points");
  const std::vector<eval::ScanFlags> scans =
      FLAGS_scans.empty() ? std::vector<eval::ScanFlags>{} : eval::ReadScanFlags(FLAGS_scans);
  const sim::SceneSpec scene = LoadSequenceScene(FLAGS_sequence);
  const eval::Sim3 T_sim_odom = MapAlignment(FLAGS_sequence);
  sim::SurfaceDistanceParams dp;
  dp.max_distance = FLAGS_max_distance;
  const sim::SurfaceDistance surfaces(*scene.scene, dp);

  std::vector<io::PcdPoint> aligned = map;
  std::vector<double> distances, times;
  distances.reserve(map.size());
  times.reserve(map.size());
  for (io::PcdPoint& q : aligned) {
    if (!q.p.allFinite()) throw InputError(FLAGS_map + " holds a non-finite point");
    const Eigen::Vector3d p_sim = T_sim_odom * q.p.cast<double>();
    q.p = p_sim.cast<float>();
    distances.push_back(surfaces.Distance(p_sim));
    times.push_back(q.time);
  }
  const eval::MapEvalResult result = eval::EvaluateMap(distances, times, params, scans);
  std::cout << eval::FormatMapTable(result);

  fs::create_directories(FLAGS_out);
  const std::string json = (fs::path(FLAGS_out) / "map_eval.json").string();
  eval::WriteMapEvalJson(json, result, {FLAGS_map, scene.file, TrajectoryPath(), FLAGS_align});
  std::cout << "wrote " << json;
  if (FLAGS_write_points) {
    std::vector<io::PcdPoint> out = aligned;
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i].intensity = static_cast<float>(distances[i]);
    const std::string pcd = (fs::path(FLAGS_out) / "map_distance.pcd").string();
    io::WritePcd(pcd, out, /*with_time=*/true);
    std::cout << " and " << pcd;
  }
  std::cout << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ealio::apps::ParseFlags(
      &argc, &argv,
      "map accuracy against the simulated scene's true surfaces\n"
      "  ealio_map_eval --map RUN/map.pcd --sequence SEQ_DIR [--scans RUN/scans.csv] --out DIR",
      __FILE__);
  try {
    return Run();
  } catch (const eval::EvalError& e) {
    std::cerr << "ealio_map_eval: " << eval::ToString(e.code()) << ": " << e.what() << "\n";
  } catch (const io::IoError& e) {
    std::cerr << "ealio_map_eval: " << io::ToString(e.code()) << ": " << e.what() << "\n";
  } catch (const sim::SimError& e) {
    std::cerr << "ealio_map_eval: scene: " << e.what() << "\n";
  } catch (const InputError& e) {
    std::cerr << "ealio_map_eval: " << e.what() << "\n";
  } catch (const UsageError& e) {
    std::cerr << "ealio_map_eval: " << e.what() << " (see --help)\n";
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "ealio_map_eval: " << e.what() << "\n";
  }
  return 1;
}
