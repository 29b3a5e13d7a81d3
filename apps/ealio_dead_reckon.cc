// ealio_dead_reckon: the IMU-only bound of a sequence (eval/dead_reckoning.h). Integrates a
// bag's accelerometer with the reference's attitude, initial velocity and a given bias, and
// writes the trajectory for ealio_eval. With --axis only that world direction is
// dead-reckoned: its APE is what the IMU's noise alone costs along a direction nothing else
// measures, e.g. the axis of a featureless tunnel.
//
//   ealio_dead_reckon --bag seq.bag --ref ground_truth.tum --imu_topic /livox/imu --acc_unit g
//                     --bias_acc "bx by bz" [--bias_acc_end "..."] [--axis "1 0 0"]
//                     --out dead_reckoning.tum   (one line)
//
// Exits 1 with one message naming the cause on bad input, 2 on a usage error.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "apps/flags.h"
#include "eval/dead_reckoning.h"
#include "eval/eval_error.h"
#include "eval/frames.h"
#include "io/bag_reader.h"
#include "io/io_error.h"
#include "io/trajectory.h"

DEFINE_string(bag, "",
              "bag (ROS1 .bag, rosbag2 folder, .db3 or .mcap) holding the IMU (sensor_msgs/Imu)");
DEFINE_string(imu_topic, "/livox/imu", "IMU topic; it must be the reference's body frame");
DEFINE_string(acc_unit, "g", "unit of the accelerometer: g (Livox) or m/s^2");
DEFINE_string(ref, "",
              "reference trajectory (TUM), T_world_body with body = the IMU (not the VLP-16 "
              "ground truth of the simulated avia+vlp16 and vlp16 rigs)");
DEFINE_string(bias_acc, "0 0 0", "accelerometer bias at the reference's start, m/s^2");
DEFINE_string(bias_acc_end, "", "bias at the reference's end (linear between); empty: constant");
DEFINE_double(static_bias_seconds, 0.0,
              "> 0: the start bias is the one a static start of this many seconds gives");
DEFINE_string(axis, "", "world direction to dead-reckon alone; empty: all three");
DEFINE_double(gravity, 9.80665, "magnitude of gravity along world -z, m/s^2");
DEFINE_string(out, "", "trajectory to write (TUM)");

namespace {

using ealio::StampedPose;
namespace eval = ealio::eval;
namespace io = ealio::io;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double AccScale() {
  if (FLAGS_acc_unit == "g") return io::kStandardGravity;
  if (FLAGS_acc_unit == "m/s^2") return 1.0;
  throw UsageError("--acc_unit must be g or m/s^2, not \"" + FLAGS_acc_unit + "\"");
}

eval::DeadReckoningParams ParamsFromFlags() {
  eval::DeadReckoningParams params;
  params.bias_acc_start = eval::ParseVector3(FLAGS_bias_acc, "--bias_acc");
  if (!FLAGS_bias_acc_end.empty()) {
    params.bias_acc_end = eval::ParseVector3(FLAGS_bias_acc_end, "--bias_acc_end");
  }
  params.static_bias_seconds = FLAGS_static_bias_seconds;
  if (!FLAGS_axis.empty()) params.axis = eval::ParseVector3(FLAGS_axis, "--axis");
  params.gravity = Eigen::Vector3d(0.0, 0.0, -FLAGS_gravity);
  return params;
}

// A non-finite sample would turn every pose after it into NaN: it is dropped, and said so.
std::vector<ealio::ImuSample> FiniteSamples(std::vector<ealio::ImuSample> samples) {
  const auto bad = [](const ealio::ImuSample& s) {
    return !(std::isfinite(s.time) && s.acc.allFinite() && s.gyro.allFinite());
  };
  const auto kept_end = std::remove_if(samples.begin(), samples.end(), bad);
  const auto dropped = samples.end() - kept_end;
  if (dropped > 0) {
    std::cerr << "ealio_dead_reckon: warning: " << dropped << " non-finite IMU samples of "
              << FLAGS_imu_topic << " in " << FLAGS_bag << " dropped\n";
  }
  samples.erase(kept_end, samples.end());
  return samples;
}

int Run() {
  if (FLAGS_bag.empty() || FLAGS_ref.empty() || FLAGS_out.empty()) {
    throw UsageError("--bag, --ref and --out are required");
  }
  const eval::DeadReckoningParams params = ParamsFromFlags();
  const std::vector<StampedPose> reference = io::ReadTum(FLAGS_ref);
  if (reference.empty()) {
    throw io::IoError(io::IoErrorCode::kBadFormat, FLAGS_ref + ": the reference has no poses");
  }
  std::vector<std::string> reader_warnings;
  const std::vector<ealio::ImuSample> imu =
      io::ReadImuStream(FLAGS_bag, FLAGS_imu_topic, AccScale(), &reader_warnings);
  for (const std::string& w : reader_warnings) {
    std::cerr << "ealio_dead_reckon: warning: " << w << "\n";
  }
  const std::vector<StampedPose> track = eval::DeadReckon(FiniteSamples(imu), reference, params);
  io::WriteTum(FLAGS_out, track);
  std::cout << "wrote " << track.size() << " poses to " << FLAGS_out << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ealio::apps::ParseFlags(
      &argc, &argv,
      "the IMU-only bound: a bag's accelerometer integrated with the reference's attitude\n"
      "  ealio_dead_reckon --bag B --ref gt.tum --bias_acc \"bx by bz\" [--axis \"1 0 0\"] "
      "--out dr.tum",
      __FILE__);
  try {
    return Run();
  } catch (const eval::EvalError& e) {
    std::cerr << "ealio_dead_reckon: " << eval::ToString(e.code()) << ": " << e.what() << "\n";
    if (e.code() == eval::EvalErrorCode::kBadParameter) return 2;  // a flag, not the data
  } catch (const io::IoError& e) {
    std::cerr << "ealio_dead_reckon: " << io::ToString(e.code()) << ": " << e.what() << "\n";
  } catch (const UsageError& e) {  // the rule of every tool: a usage error is 2
    std::cerr << "ealio_dead_reckon: " << e.what() << " (see --help)\n";
    return 2;
  }
  return 1;
}
