// ealio_run: runs the odometry on a bag file or a folder of point clouds and writes a run folder.
//
//   ealio_run --bag B [--config C] --out DIR [--mode full] [--start S --duration D]
//             [--frame imu|lidar|gt] [--write_bag] [--lidar_topic T] [--imu_topic T]
//             [--map_poses ground_truth.tum]
//
//   ealio_run --clouds DIR [--imu_csv F] --config C --out DIR ...   (io/cloud_folder.h; without
//             an IMU the odometry runs the LiDAR alone, lio/constant_velocity.h)
//
// Without --config (or where C leaves sensor keys out) the sensor keys are inferred from the
// bag (lio/config_inference.h); DIR/config_used.yaml is the complete configuration used.
//
// Exit codes (README, "Exit codes"): 0 the run is what was asked (summary "completed"); 1 an
// input or run error (bad bag, write failure); 2 bad arguments or config, or a folder another
// run is writing; 3 a degraded run: no scan estimated ("failed") or the LiDAR used in fewer
// than --min_lidar_share of the scans ("degraded"); 128 + the signal's number when stopped by
// SIGINT (130, Ctrl-C), SIGTERM (143) or SIGPIPE (141, a closed pipe on stderr). A signal
// stops the run after the message in hand; the run folder is then finished (map.pcd, summary
// "interrupted") like any other, and further signals during that are ignored.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gflags/gflags.h>

#include "apps/flags.h"
#include "eval/pose_track.h"
#include "io/bag_reader.h"
#include "io/bag_writer.h"
#include "io/cloud_folder.h"
#include "io/config_dir.h"
#include "io/io_error.h"
#include "io/trajectory.h"
#include "lio/config.h"
#include "lio/config_inference.h"
#include "lio/config_writer.h"
#include "lio/imu_initializer.h"
#include "lio/memory_retention.h"
#include "lio/odometry.h"
#include "lio/run_writer.h"

DEFINE_string(bag, "", "input bag: ROS1 .bag, rosbag2 folder, .db3 or .mcap");
DEFINE_string(clouds, "",
              "input folder of point clouds (.pcd, .ply, KITTI .bin), instead of --bag");
DEFINE_string(imu_csv, "",
              "with --clouds: IMU samples, t wx wy wz ax ay az a line (else LiDAR only)");
DEFINE_string(config, "", "YAML configuration (config/*.yaml); without it, inferred from the bag");
DEFINE_string(lidar_topic, "", "the LiDAR topic (default: the config's, or inferred)");
DEFINE_string(imu_topic, "", "the IMU topic (default: the config's, or inferred)");
DEFINE_string(out, "", "output run folder");
DEFINE_string(mode, "", "baseline, angle or full (default: the config's estimator.mode)");
DEFINE_double(start, -1.0, "seconds after the bag's start to begin (default: the config's)");
DEFINE_double(duration, -1.0, "seconds to process (default: the config's; 0 = to the end)");
DEFINE_int32(window_size, 0, "sliding-window states (default: the config's)");
DEFINE_int32(threads, 0, "threads per scan, 0 = every core (default: the config's threads)");
DEFINE_string(frame, "imu", "frame of trajectory.tum: imu, lidar or gt (extrinsics.imu_gt)");
DEFINE_string(map_poses, "",
              "lay the map at these poses (TUM, of the ground truth's frame, extrinsics.imu_gt) "
              "instead of at the estimates: the registration's error apart from the map's");
DEFINE_bool(write_bag, false, "also write the estimate as nav_msgs/Odometry to DIR/odometry.bag");
DEFINE_string(progress, "auto",
              "a progress line on stderr: auto (only when stderr is a terminal), true, false");
DEFINE_double(min_lidar_share, 0.5,
              "share of the scans the LiDAR must constrain; below it the run is degraded (exit 3)");

namespace {

constexpr int kExitInputError = 1;
constexpr int kExitUsageError = 2;
constexpr int kExitDegraded = 3;
// odometry.bag's chunk size: about 25 estimates, 2.5 s of a 10 Hz LiDAR.
constexpr std::uint32_t kOdometryChunkBytes = 16 * 1024;

// The first signal received; 0 while running. Lock-free, so safe to set in the handler.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);
void OnSignal(int sig) {
  int none = 0;
  g_signal.compare_exchange_strong(none, sig);
}

const char* SignalName(int sig) {
  return sig == SIGINT    ? "SIGINT"
         : sig == SIGTERM ? "SIGTERM"
         : sig == SIGPIPE ? "SIGPIPE"
                          : "a signal";
}

void InstallSignalHandlers() {
  struct sigaction action = {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // the handler stays installed: a second Ctrl-C is harmless
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // A closed pipe on stderr (`ealio_run ... 2>&1 | head`) stops the run like SIGTERM, with
  // its folder finished, instead of killing it mid-write; later writes to the pipe fail
  // quietly.
  sigaction(SIGPIPE, &action, nullptr);
}

struct Args {
  ealio::lio::ResolvedConfig resolved;  // config_used.yaml
  ealio::lio::Config config;
  Eigen::Isometry3d T_imu_out = Eigen::Isometry3d::Identity();
  std::shared_ptr<const std::vector<ealio::StampedPose>> map_poses;  // --map_poses, or null
};

bool FlagGiven(const char* name) { return !gflags::GetCommandLineFlagInfoOrDie(name).is_default; }

// A window flag given on the command line must be a finite number of seconds >= 0: NaN or
// inf would otherwise select nothing, or everything, without a word.
void CheckSeconds(const char* name, double value) {
  if (FlagGiven(name) && !(std::isfinite(value) && value >= 0.0)) {
    throw std::invalid_argument(std::string("--") + name + " must be a finite number of seconds " +
                                ">= 0, not " + std::to_string(value));
  }
}

// A cloud folder brings its own IMU or none: the config's topics do not apply, and without an
// IMU file the odometry runs the LiDAR alone.
void UseCloudFolder(ealio::lio::Config* config) {
  if (config->odometry.lidar_only.enabled && !FLAGS_imu_csv.empty()) {
    throw std::invalid_argument("--imu_csv given, but " + FLAGS_config +
                                " runs the LiDAR alone (input.imu_topic: none)");
  }
  if (FLAGS_imu_csv.empty()) config->odometry.lidar_only.enabled = true;
}

std::string InputPath() { return FLAGS_bag.empty() ? FLAGS_clouds : FLAGS_bag; }

std::unique_ptr<ealio::io::MeasurementReader> OpenInput(const ealio::io::BagReaderParams& in) {
  if (FLAGS_clouds.empty()) return std::make_unique<ealio::io::BagReader>(FLAGS_bag, in);
  ealio::io::CloudFolderParams p;
  p.imu_csv = FLAGS_imu_csv;
  p.imu_acc_scale = in.imu_acc_scale;
  p.start = in.start;
  p.duration = in.duration;
  return std::make_unique<ealio::io::CloudFolderReader>(FLAGS_clouds, p);
}

// The flags that set configuration keys, written into config_used.yaml as such.
std::vector<std::pair<std::string, std::string>> FlagOverrides() {
  std::vector<std::pair<std::string, std::string>> o;
  if (!FLAGS_mode.empty())
    o.emplace_back("estimator.mode", ToString(ealio::lio::ParseMode(FLAGS_mode)));
  if (FlagGiven("start")) o.emplace_back("input.start", ealio::lio::YamlNumber(FLAGS_start));
  if (FlagGiven("duration"))
    o.emplace_back("input.duration", ealio::lio::YamlNumber(FLAGS_duration));
  if (FlagGiven("window_size"))
    o.emplace_back("estimator.window_size", std::to_string(FLAGS_window_size));
  if (FlagGiven("threads")) o.emplace_back("threads", std::to_string(FLAGS_threads));
  return o;
}

Args ParseArgs() {
  if (FLAGS_bag.empty() == FLAGS_clouds.empty() || FLAGS_out.empty()) {
    throw std::invalid_argument("--bag (or --clouds) and --out are required (see --help)");
  }
  if (!FLAGS_clouds.empty() && FLAGS_config.empty()) {
    throw std::invalid_argument("--clouds needs --config: a folder of clouds names no sensor");
  }
  if (!FLAGS_imu_csv.empty() && FLAGS_clouds.empty()) {
    throw std::invalid_argument("--imu_csv goes with --clouds");
  }
  CheckSeconds("start", FLAGS_start);
  CheckSeconds("duration", FLAGS_duration);
  if (FlagGiven("threads") && FLAGS_threads < 0) {
    throw std::invalid_argument("--threads must be >= 0 (0: every core), not " +
                                std::to_string(FLAGS_threads));
  }
  if (FlagGiven("window_size") && FLAGS_window_size < 1) {
    throw std::invalid_argument("--window_size must be at least 1, not " +
                                std::to_string(FLAGS_window_size));
  }
  if (!(FLAGS_min_lidar_share >= 0.0 && FLAGS_min_lidar_share <= 1.0)) {
    throw std::invalid_argument("--min_lidar_share must be in [0, 1]");
  }
  Args a;
  a.resolved =
      ealio::lio::ResolveConfig({FLAGS_bag, FLAGS_config, FLAGS_lidar_topic, FLAGS_imu_topic,
                                 FlagOverrides(), ealio::io::ShippedConfigDir()});
  a.config = a.resolved.config;
  // The ground truth is for evaluation only: the odometry never reads it, so a bag without
  // it runs all the same.
  a.config.input.gt_topic.clear();
  if (!FLAGS_clouds.empty()) UseCloudFolder(&a.config);
  if (FLAGS_frame == "lidar") {
    a.T_imu_out = a.config.odometry.T_imu_lidar;
  } else if (FLAGS_frame == "gt") {
    if (!a.config.has_imu_gt) {
      throw std::invalid_argument("--frame gt needs extrinsics.imu_gt in " + FLAGS_config);
    }
    a.T_imu_out = a.config.T_imu_gt;
  } else if (FLAGS_frame != "imu") {
    throw std::invalid_argument("--frame must be imu, lidar or gt, not '" + FLAGS_frame + "'");
  }
  if (!FLAGS_map_poses.empty()) {
    a.map_poses = std::make_shared<const std::vector<ealio::StampedPose>>(
        ealio::io::ReadTum(FLAGS_map_poses));
    if (a.map_poses->size() < 2) {
      throw std::invalid_argument("--map_poses: " + FLAGS_map_poses + " holds fewer than 2 poses");
    }
  }
  return a;
}

// --map_poses as the odometry's pose source: the file's poses are of the ground truth's frame
// (the IMU's where the config has no extrinsics.imu_gt), interpolated to the scan's time.
ealio::lio::Odometry::PoseSource MapPoseSource(const Args& a) {
  auto track = std::make_shared<ealio::eval::PoseTrack>(*a.map_poses);
  const Eigen::Isometry3d T_gt_imu =
      a.config.has_imu_gt ? a.config.T_imu_gt.inverse() : Eigen::Isometry3d::Identity();
  return [poses = a.map_poses, track, T_gt_imu](double t) -> std::optional<Eigen::Isometry3d> {
    if (!(t >= track->start_time() && t <= track->end_time())) return std::nullopt;
    return track->At(t).Transform() * T_gt_imu;
  };
}

// stderr as a person reads it: the progress line is drawn only on a terminal (in a log file
// its carriage returns would make one endless line) and is ended before any other line.
class Terminal {
 public:
  // `mode`: "auto" (only on a terminal), "true" or "false"; throws std::invalid_argument.
  void Init(const std::string& mode) {
    if (mode != "auto" && mode != "true" && mode != "false") {
      throw std::invalid_argument("--progress must be auto, true or false, not '" + mode + "'");
    }
    progress_ = mode == "true" || (mode == "auto" && ::isatty(STDERR_FILENO));
  }
  // A message's stamp: the first one is the bag's start, which warnings are timed from.
  void SeeStamp(double t) {
    if (std::isnan(bag_start_)) bag_start_ = t;
  }
  void Progress(const ealio::lio::Estimate& e, int scans, double wall_s) {
    if (!progress_) return;
    const double bag_seconds = e.time - bag_start_;
    const double s_deg = e.has_degeneracy ? e.degeneracy.assessment.s_deg : 0.0;
    std::fprintf(stderr, "\r  scans %6d | data %7.1f s | real-time x%5.1f | s_deg %.3f%s   ", scans,
                 bag_seconds, wall_s > 0 ? bag_seconds / wall_s : 0.0, s_deg,
                 e.has_degeneracy && e.degeneracy.gated ? " gated" : "      ");
    open_ = true;
  }
  void Line(const std::string& text) {
    EndProgress();
    std::cerr << text << "\n";
  }
  void EndProgress() {
    if (open_) std::fputc('\n', stderr);
    open_ = false;
  }
  // "t=<stamp>: ..." (the odometry's form; the files keep it) as "<seconds into the bag> s: ...".
  std::string BagTime(const std::string& w) const {
    if (std::isnan(bag_start_) || w.rfind("t=", 0) != 0) return w;
    const std::size_t colon = w.find(": ");
    char* end = nullptr;
    const double t = std::strtod(w.c_str() + 2, &end);
    if (colon == std::string::npos || end != w.c_str() + colon) return w;
    char head[48];
    std::snprintf(head, sizeof(head), "%.3f s: ", t - bag_start_);
    return head + w.substr(colon + 2);
  }

 private:
  bool progress_ = false;
  bool open_ = false;
  double bag_start_ = std::numeric_limits<double>::quiet_NaN();
};

Terminal g_terminal;

void PrintWarning(const std::string& w) { g_terminal.Line("warning: " + g_terminal.BagTime(w)); }

// Prints a warning and counts it in summary.json (an estimate's warnings are counted with it).
void Warn(const std::string& w, ealio::lio::RunWriter* writer) {
  PrintWarning(w);
  writer->CountWarning();
}

// Why the odometry never started, for a run that estimated nothing: it replays the IMU
// samples the odometry saw into an initialiser of its own, which keeps its last reason.
class InitWitness {
 public:
  explicit InitWitness(const ealio::lio::ImuInitParams& params)
      : params_(params), initializer_(params) {}

  void Add(const ealio::ImuSample& s) {
    if (!s.acc.allFinite() || !s.gyro.allFinite() || !std::isfinite(s.time)) return;
    if (samples_ > 0 && s.time <= last_) return;
    if (samples_++ == 0) first_ = s.time;
    last_ = s.time;
    try {
      initializer_.Add(s);
    } catch (const std::exception&) {  // the odometry throws the same error itself
    }
  }

  std::string Reason() const {
    std::ostringstream ss;
    if (samples_ == 0) return "no IMU sample was read (check input.imu_topic and the window)";
    ss << "the static IMU initialisation never completed";
    if (!initializer_.last_rejection().empty()) {
      ss << ": " << initializer_.last_rejection()
         << " (it needs init.duration = " << params_.duration
         << " s of still data; --start may have skipped the still start)";
    } else {
      ss << ": the IMU data spans " << last_ - first_
         << " s, less than init.duration = " << params_.duration << " s";
    }
    return ss.str();
  }

 private:
  ealio::lio::ImuInitParams params_;
  ealio::lio::ImuInitializer initializer_;
  int samples_ = 0;
  double first_ = 0.0, last_ = 0.0;
};

// Warns once per stretch of scans the LiDAR does not constrain, even where the guard cannot
// restart (an empty map): an IMU-only run must never look like a registered one.
class LidarUseWatch {
 public:
  explicit LidarUseWatch(int limit) : limit_(limit) {}
  void Add(const ealio::lio::Estimate& e, ealio::lio::RunWriter* writer) {
    run_ = e.lidar_used ? 0 : run_ + 1;
    if (run_ != limit_) return;
    std::ostringstream ss;
    ss.precision(15);
    ss << "t=" << e.time << ": " << run_ << " scans in a row without LiDAR registration (map "
       << e.map_voxels << " voxels, " << e.points_downsampled
       << " usable points in this scan); IMU prediction only";
    Warn(ss.str(), writer);
  }

 private:
  int limit_;
  int run_ = 0;
};

// The odometry restarts across an IMU gap at constant velocity, which is sound for seconds;
// across a longer one (a paused or concatenated recording) the positions after it are an
// extrapolation: warned, and the run is degraded.
class ImuGapWatch {
 public:
  static constexpr double kMaxTrustedGap = 60.0;  // s

  void Add(const ealio::ImuSample& s, ealio::lio::RunWriter* writer) {
    if (!std::isfinite(s.time)) return;
    if (last_ && s.time - *last_ > kMaxTrustedGap) {
      std::ostringstream ss;
      ss.precision(15);
      char gap[32];
      std::snprintf(gap, sizeof(gap), "%.3f", s.time - *last_);
      ss << "t=" << s.time << ": IMU gap of " << gap << " s (over " << kMaxTrustedGap
         << " s): the restart after it extrapolates the velocity across it; the positions "
         << "after it are not trustworthy";
      note_ = ss.str();
      Warn(note_, writer);
    }
    if (!last_ || s.time > *last_) last_ = s.time;
  }
  const std::string& note() const { return note_; }  // empty if no such gap

 private:
  std::optional<double> last_;
  std::string note_;
};

// What the reader dropped before the odometry saw it, in one line at the end: points and
// messages lost without it would be invisible.
void WarnReaderTotals(const ealio::io::BagStats& stats, ealio::lio::RunWriter* writer) {
  std::ostringstream ss;
  const std::pair<std::uint64_t, const char*> totals[] = {
      {stats.points_dropped_nonfinite, "non-finite points"},
      {stats.points_dropped_time, "points timed off their scan"},
      {stats.stamps_dropped, "messages with an outlier stamp"},
      {stats.messages_skipped, "undecodable messages"},
      {stats.damage_skipped, "damaged records or chunks"}};
  for (const auto& [count, what] : totals) {
    if (count > 0) ss << (ss.tellp() > 0 ? ", " : "") << count << " " << what;
  }
  if (ss.tellp() > 0) Warn("the bag reader dropped " + ss.str(), writer);
}

// Streams the bag through the odometry; returns "interrupted" or "completed".
std::string Run(const Args& a, ealio::lio::RunWriter* writer, ealio::io::BagWriter* bag_out,
                ealio::lio::Odometry* odometry, InitWitness* witness, ImuGapWatch* gaps) {
  const std::unique_ptr<ealio::io::MeasurementReader> input = OpenInput(a.config.input);
  ealio::io::MeasurementReader& reader = *input;
  const auto wall0 = std::chrono::steady_clock::now();
  LidarUseWatch watch(std::max(1, a.config.odometry.guard.max_lidar_lost_scans));
  odometry->SetCallback([&](const ealio::lio::Estimate& e) {
    writer->Add(e);
    for (const std::string& w : e.warnings) PrintWarning(w);
    watch.Add(e, writer);
    if (bag_out) bag_out->WriteOdometry("/ealio/odometry", e.state, "world", "imu");
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    g_terminal.Progress(e, writer->scans(), wall);
  });
  ealio::io::BagMessage msg;
  size_t reader_warnings = 0;
  auto reader_news = [&] {  // the reader's findings, each printed and counted once
    for (; reader_warnings < reader.warnings().size(); ++reader_warnings) {
      Warn(reader.warnings()[reader_warnings], writer);
    }
  };
  reader_news();
  while (g_signal == 0 && reader.Next(&msg)) {
    reader_news();
    g_terminal.SeeStamp(msg.stamp);
    if (msg.kind == ealio::io::BagMessageKind::kImu) {
      if (!odometry->initialized()) witness->Add(msg.imu);
      gaps->Add(msg.imu, writer);
      odometry->AddImu(msg.imu);
    } else if (msg.kind == ealio::io::BagMessageKind::kLidar) {
      odometry->AddScan(msg.scan);
    }
    for (const std::string& w : odometry->TakeWarnings()) Warn(w, writer);
  }
  reader_news();
  g_terminal.EndProgress();
  WarnReaderTotals(reader.stats(), writer);
  return g_signal != 0 ? "interrupted" : "completed";
}

// A completed run that is not what was asked: "failed" (no scan estimated) or "degraded"
// (the LiDAR constrained too few scans), with the reason as a note.
std::string JudgeCompletedRun(const ealio::lio::RunWriter& writer,
                              const ealio::lio::Odometry& odometry, const InitWitness& witness,
                              const ImuGapWatch& gaps, std::vector<std::string>* notes) {
  const int scans = writer.scans(), used = scans - writer.imu_only_scans();
  if (scans == 0) {
    notes->push_back("no scan estimated: " +
                     (odometry.initialized()
                          ? std::string("no LiDAR scan after the IMU initialisation (check "
                                        "input.lidar_topic, the window and the per-point times)")
                          : witness.Reason()));
    return "failed";
  }
  if (used < FLAGS_min_lidar_share * scans) {
    std::ostringstream ss;
    ss << "the LiDAR constrained " << used << " of " << scans << " scans, fewer than "
       << FLAGS_min_lidar_share * 100 << " % (--min_lidar_share): the trajectory is mostly "
       << "IMU prediction";
    notes->push_back(ss.str());
    return "degraded";
  }
  if (!gaps.note().empty()) {
    notes->push_back(gaps.note());
    return "degraded";
  }
  return "completed";
}

}  // namespace

int main(int argc, char** argv) {
  ealio::apps::ParseFlags(&argc, &argv,
                          "ealio_run --bag B [--config C] | --clouds DIR --config C --out DIR "
                          "[--mode full]",
                          __FILE__);
  InstallSignalHandlers();
  ealio::lio::RetainFreedMemory();  // no page faults on every scan's buffers

  Args args;
  std::unique_ptr<ealio::lio::Odometry> odometry;
  try {
    g_terminal.Init(FLAGS_progress);
    args = ParseArgs();
    std::cerr << ealio::lio::DescribeInference(args.resolved);
  } catch (const ealio::io::IoError& e) {  // the bag the configuration is read from
    std::cerr << "ealio_run: " << e.what() << "\n";
    return kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << "ealio_run: " << e.what() << "\n";
    return kExitUsageError;
  }
  try {  // the modules' own checks of their parameters, which the config's ranges cover
    odometry = std::make_unique<ealio::lio::Odometry>(args.config.odometry);
    if (args.map_poses) odometry->SetMapPoses(MapPoseSource(args));
  } catch (const std::exception& e) {
    std::cerr << "ealio_run: " << (FLAGS_config.empty() ? "config_used.yaml" : FLAGS_config) << ": "
              << e.what() << "\n";
    return kExitUsageError;
  }
  std::unique_ptr<ealio::lio::RunWriter> writer;
  InitWitness witness(args.config.odometry.init);
  ImuGapWatch gaps;
  int code = 0;
  std::string status;
  std::vector<std::string> notes;
  try {
    ealio::lio::RunInfo info{InputPath(),
                             FLAGS_config.empty() ? FLAGS_out + "/config_used.yaml" : FLAGS_config,
                             ealio::lio::ToString(args.config.odometry.estimator.mode),
                             FLAGS_frame,
                             args.config.odometry.estimator.window_size,
                             args.resolved.InferredKeys(),
                             FLAGS_map_poses};
    writer = std::make_unique<ealio::lio::RunWriter>(FLAGS_out, info, args.T_imu_out);
    writer->WriteConfigUsed(args.resolved.yaml);
    for (size_t i = 0; i < args.resolved.warnings.size(); ++i) writer->CountWarning();
    std::unique_ptr<ealio::io::BagWriter> bag_out;
    if (FLAGS_write_bag) {  // small uncompressed chunks: a killed run keeps all but the last
      bag_out = std::make_unique<ealio::io::BagWriter>(
          FLAGS_out + "/odometry.bag", ealio::io::BagCompression::kNone, kOdometryChunkBytes);
    }
    status = Run(args, writer.get(), bag_out.get(), odometry.get(), &witness, &gaps);
    if (status == "interrupted") {
      code = 128 + g_signal;
      notes.push_back(std::string("stopped by ") + SignalName(g_signal));
    } else {
      status = JudgeCompletedRun(*writer, *odometry, witness, gaps, &notes);
      if (status != "completed") code = kExitDegraded;
    }
  } catch (const ealio::lio::RunFolderBusy& e) {  // nothing of the other run is touched
    std::cerr << "ealio_run: " << e.what() << "\n";
    return kExitUsageError;
  } catch (const std::exception& e) {
    g_terminal.Line(std::string("ealio_run: ") + e.what());
    status = std::string("error: ") + e.what();
    code = kExitInputError;
  }
  for (const std::string& n : notes) {
    std::cerr << "ealio_run: " << status << ": " << g_terminal.BagTime(n) << "\n";
  }
  if (!writer) return code;
  // Whatever happened, keep what the run has: the map, then the summary, which says if the
  // map could not be written.
  try {
    writer->WriteMap(odometry->map());
  } catch (const std::exception& e) {
    std::cerr << "ealio_run: could not write the map: " << e.what() << "\n";
    if (code == 0 || code == kExitDegraded) status = std::string("error: ") + e.what();
    notes.push_back(std::string("map.pcd not written: ") + e.what());
    code = code ? code : kExitInputError;
  }
  try {
    writer->WriteSummary(status, notes);
  } catch (const std::exception& e) {
    std::cerr << "ealio_run: could not write the summary: " << e.what() << "\n";
    code = code ? code : kExitInputError;
  }
  // The error itself was printed when it happened; the last line says what the folder holds.
  const std::string outcome =
      status.rfind("error: ", 0) == 0 ? "stopped by the error above" : status;
  std::cerr << "ealio_run: " << outcome << ", " << writer->OneLineSummary() << " -> " << FLAGS_out
            << " (trajectory.tum, scans.csv, map.pcd, summary.json)\n";
  return code;
}
