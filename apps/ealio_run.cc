// ealio_run: runs the odometry on a bag file and writes a run folder.
//
//   ealio_run --bag B --config C --out DIR [--mode full] [--start S --duration D]
//             [--frame imu|lidar|gt] [--write_bag]
//
// Exit codes: 0 completed, 1 a run error (bad bag, write failure), 2 bad arguments or config,
// 128 + the signal's number when stopped by SIGINT (130, Ctrl-C) or SIGTERM (143). A signal
// stops the run after the message in hand; the run folder is then finished (map.pcd, summary
// "interrupted") like any other, and further signals during that are ignored.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "io/bag_reader.h"
#include "io/bag_writer.h"
#include "io/io_error.h"
#include "lio/config.h"
#include "lio/memory_retention.h"
#include "lio/odometry.h"
#include "lio/run_writer.h"

DEFINE_string(bag, "", "input ROS1 bag");
DEFINE_string(config, "", "YAML configuration (config/*.yaml)");
DEFINE_string(out, "", "output run folder");
DEFINE_string(mode, "", "baseline, angle or full (default: the config's estimator.mode)");
DEFINE_double(start, -1.0, "seconds after the bag's start to begin (default: the config's)");
DEFINE_double(duration, -1.0, "seconds to process (default: the config's; 0 = to the end)");
DEFINE_int32(window_size, 0, "sliding-window states (default: the config's)");
DEFINE_string(frame, "imu", "frame of trajectory.tum: imu, lidar or gt (extrinsics.imu_gt)");
DEFINE_bool(write_bag, false, "also write the estimate as nav_msgs/Odometry to DIR/odometry.bag");
DEFINE_bool(progress, true, "show a progress line on stderr");

namespace {

// The first signal received; 0 while running. Lock-free, so safe to set in the handler.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);
void OnSignal(int sig) {
  int none = 0;
  g_signal.compare_exchange_strong(none, sig);
}

const char* SignalName(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal";
}

void InstallSignalHandlers() {
  struct sigaction action = {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // the handler stays installed: a second Ctrl-C is harmless
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

struct Args {
  ealio::lio::Config config;
  Eigen::Isometry3d T_imu_out = Eigen::Isometry3d::Identity();
};

Args ParseArgs() {
  if (FLAGS_bag.empty() || FLAGS_config.empty() || FLAGS_out.empty()) {
    throw std::invalid_argument("--bag, --config and --out are required (see --help)");
  }
  Args a;
  a.config = ealio::lio::LoadConfig(FLAGS_config);
  if (!FLAGS_mode.empty()) {
    ealio::lio::ApplyMode(ealio::lio::ParseMode(FLAGS_mode), &a.config.odometry);
  }
  if (FLAGS_start >= 0.0) a.config.input.start = FLAGS_start;
  if (FLAGS_duration >= 0.0) a.config.input.duration = FLAGS_duration;
  if (FLAGS_window_size > 0) a.config.odometry.estimator.window_size = FLAGS_window_size;
  if (FLAGS_frame == "lidar") {
    a.T_imu_out = a.config.odometry.T_imu_lidar;
  } else if (FLAGS_frame == "gt") {
    a.T_imu_out = a.config.T_imu_gt;
  } else if (FLAGS_frame != "imu") {
    throw std::invalid_argument("--frame must be imu, lidar or gt, not '" + FLAGS_frame + "'");
  }
  return a;
}

void Progress(const ealio::lio::Estimate& e, int scans, double bag_seconds, double wall_s) {
  if (!FLAGS_progress) return;
  const double s_deg = e.has_degeneracy ? e.degeneracy.assessment.s_deg : 0.0;
  std::fprintf(stderr, "\r  scans %6d | data %7.1f s | real-time x%5.1f | s_deg %.3f%s   ", scans,
               bag_seconds, wall_s > 0 ? bag_seconds / wall_s : 0.0, s_deg,
               e.has_degeneracy && e.degeneracy.gated ? " gated" : "      ");
}

// Streams the bag through the odometry; returns the final status for summary.json.
std::string Run(const Args& a, ealio::lio::RunWriter* writer, ealio::io::BagWriter* bag_out,
                ealio::lio::Odometry* odometry) {
  ealio::io::BagReader reader(FLAGS_bag, a.config.input);
  const auto wall0 = std::chrono::steady_clock::now();
  double first_stamp = -1.0;
  odometry->SetCallback([&](const ealio::lio::Estimate& e) {
    writer->Add(e);
    for (const std::string& w : e.warnings) std::cerr << "\nwarning: " << w << "\n";
    if (bag_out) bag_out->WriteOdometry("/ealio/odometry", e.state, "world", "imu");
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    Progress(e, writer->scans(), e.time - first_stamp, wall);
  });
  ealio::io::BagMessage msg;
  while (g_signal == 0 && reader.Next(&msg)) {
    if (first_stamp < 0.0) first_stamp = msg.stamp;
    if (msg.kind == ealio::io::BagMessageKind::kImu) {
      odometry->AddImu(msg.imu);
    } else if (msg.kind == ealio::io::BagMessageKind::kLidar) {
      odometry->AddScan(msg.scan);
    }
    for (const std::string& w : odometry->TakeWarnings()) std::cerr << "\nwarning: " << w << "\n";
  }
  if (FLAGS_progress) std::fprintf(stderr, "\n");
  return g_signal != 0 ? "interrupted" : "completed";
}

}  // namespace

int main(int argc, char** argv) {
  gflags::SetUsageMessage("ealio_run --bag B --config C --out DIR [--mode full]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  InstallSignalHandlers();
  ealio::lio::RetainFreedMemory();  // no page faults on every scan's buffers

  Args args;
  try {
    args = ParseArgs();
  } catch (const std::exception& e) {
    std::cerr << "ealio_run: " << e.what() << "\n";
    return 2;
  }
  std::unique_ptr<ealio::lio::RunWriter> writer;
  std::unique_ptr<ealio::lio::Odometry> odometry;
  int code = 0;
  std::string status;
  try {
    ealio::lio::RunInfo info{FLAGS_bag, FLAGS_config,
                             ealio::lio::ToString(args.config.odometry.estimator.mode), FLAGS_frame,
                             args.config.odometry.estimator.window_size};
    writer = std::make_unique<ealio::lio::RunWriter>(FLAGS_out, info, args.T_imu_out);
    odometry = std::make_unique<ealio::lio::Odometry>(args.config.odometry);
    std::unique_ptr<ealio::io::BagWriter> bag_out;
    if (FLAGS_write_bag)
      bag_out = std::make_unique<ealio::io::BagWriter>(FLAGS_out + "/odometry.bag");
    status = Run(args, writer.get(), bag_out.get(), odometry.get());
    if (status == "interrupted") code = 128 + g_signal;
  } catch (const std::exception& e) {
    std::cerr << "\nealio_run: " << e.what() << "\n";
    status = std::string("error: ") + e.what();
    code = 1;
  }
  // Whatever happened, keep what the run has: the map and the summary.
  try {
    if (odometry && writer) writer->WriteMap(odometry->map());
    std::vector<std::string> notes;
    if (status == "interrupted") notes.push_back(std::string("stopped by ") + SignalName(g_signal));
    if (writer) writer->WriteSummary(status, notes);
  } catch (const std::exception& e) {
    std::cerr << "ealio_run: could not finish the outputs: " << e.what() << "\n";
    code = code ? code : 1;
  }
  if (writer)
    std::cerr << "ealio_run: " << status << ", " << writer->scans() << " scans -> " << FLAGS_out
              << "\n";
  return code;
}
