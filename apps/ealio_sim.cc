// ealio_sim: generates a simulated LiDAR-inertial sequence (bag in BotanicGarden's layout,
// ground_truth.tum, meta.yaml).
//   ealio_sim --scene garden --sensor avia --duration 120 --seed 1 --out runs/garden
//   ealio_sim --suite default --sequence long_tunnel --out runs/long_tunnel
//   ealio_sim --scene demo --duration 10 --format ros2-mcap --out runs/demo_mcap
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <string>

#include <gflags/gflags.h>

#include "apps/flags.h"
#include "sim/scene_loader.h"
#include "sim/sequence.h"
#include "sim/suite.h"

DEFINE_string(scene, "", "scene name (config/scenes/NAME.yaml) or path to a scene .yaml");
DEFINE_string(trajectory, "", "trajectory of the scene (default: its first)");
DEFINE_string(sensor, "avia",
              "avia | mid360 | vlp16 | avia+vlp16 (with --suite: replaces the entry's sensor)");
DEFINE_double(duration, 60.0, "seconds, including the static start");
DEFINE_uint64(seed, 1, "seed of the sensor noise and vibration");
DEFINE_double(speed, 0.0, "cruise speed in m/s (0: the trajectory's)");
DEFINE_string(style, "", "wheeled | handheld (empty: the trajectory's)");
DEFINE_bool(noise, true, "simulate sensor noise and IMU biases");
DEFINE_string(suite, "", "suite name or path; with --sequence, generates that entry");
DEFINE_string(sequence, "", "sequence of --suite to generate");
DEFINE_bool(list, false, "list the sequences of --suite and exit");
DEFINE_string(config_dir, "", "directory with scenes/ and suites/ (default: the installed one)");
DEFINE_string(out, "", "output directory (created)");
DEFINE_string(format, "ros1",
              "bag format: ros1 (sequence.bag, lz4 chunks) | ros2-sqlite (rosbag2 folder "
              "sequence/ with metadata.yaml and a .db3) | ros2-mcap (sequence.mcap, zstd chunks)");

namespace {

// A bar only on a terminal: in a log file its carriage returns would make one endless line.
void Progress(double fraction) {
  static const bool terminal = ::isatty(STDERR_FILENO);
  if (!terminal) return;
  const int width = 40;
  const int filled = static_cast<int>(fraction * width + 0.5);
  std::fprintf(stderr, "\r[%s%s] %3d%%", std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), static_cast<int>(fraction * 100 + 0.5));
  if (fraction >= 1.0) std::fprintf(stderr, "\n");
}

int Run() {
  const std::string config_dir =
      FLAGS_config_dir.empty() ? ealio::sim::DefaultConfigDir() : FLAGS_config_dir;
  ealio::sim::SequenceSpec spec;
  if (!FLAGS_suite.empty()) {
    const ealio::sim::Suite suite = ealio::sim::LoadSuite(FLAGS_suite, config_dir);
    if (FLAGS_list) {
      for (const auto& s : suite.sequences) {
        std::printf("%d %-14s %-10s %-6s %5.0f s  %s\n", s.difficulty, s.name.c_str(),
                    s.scene.c_str(), s.sensor.c_str(), s.duration, s.why.c_str());
      }
      return 0;
    }
    if (FLAGS_sequence.empty()) throw std::invalid_argument("--suite needs --sequence or --list");
    spec = ealio::sim::FindSequence(suite, FLAGS_sequence);
    // The suite's scenes seen through another sensor: the same motion, seed and duration.
    if (!gflags::GetCommandLineFlagInfoOrDie("sensor").is_default) spec.sensor = FLAGS_sensor;
  } else {
    if (FLAGS_scene.empty()) throw std::invalid_argument("give --scene NAME or --suite");
    spec.name = FLAGS_scene;
    spec.scene = FLAGS_scene;
    spec.trajectory = FLAGS_trajectory;
    spec.sensor = FLAGS_sensor;
    spec.duration = FLAGS_duration;
    spec.seed = FLAGS_seed;
    spec.speed = FLAGS_speed;
    spec.style = FLAGS_style;
  }
  spec.noise = FLAGS_noise;
  if (FLAGS_out.empty()) throw std::invalid_argument("give --out DIR");
  ealio::io::BagFormat format = ealio::io::BagFormat::kRos1;
  if (!ealio::io::ParseBagFormat(FLAGS_format, &format)) {
    throw std::invalid_argument("--format must be ros1, ros2-sqlite or ros2-mcap, not '" +
                                FLAGS_format + "'");
  }
  std::fprintf(stderr, "ealio_sim: %s (scene %s, %s, %.0f s, seed %llu) -> %s\n", spec.name.c_str(),
               spec.scene.c_str(), spec.sensor.c_str(), spec.duration,
               static_cast<unsigned long long>(spec.seed), FLAGS_out.c_str());
  const ealio::sim::SequenceOutput out =
      ealio::sim::GenerateSequence(spec, FLAGS_out, config_dir, Progress, format);
  std::fprintf(
      stderr, "wrote %s (%llu scans, %llu points, %llu IMU samples), %s, %s\n", out.bag.c_str(),
      static_cast<unsigned long long>(out.scans), static_cast<unsigned long long>(out.points),
      static_cast<unsigned long long>(out.imu_samples), out.ground_truth.c_str(), out.meta.c_str());
  const ealio::sim::Rig rig = ealio::sim::MakeRig(spec.sensor);
  for (const ealio::sim::ShippedPair& p : ealio::sim::ShippedPairs(rig)) {
    std::fprintf(stderr, "runs with %s (%s + %s)\n", p.config.c_str(),
                 rig.lidars[p.lidar].topic.c_str(), rig.imus[p.imu].topic.c_str());
  }
  const ealio::sim::MotionMaxima& m = out.motion;
  const ealio::sim::PlatformLimits& l = out.limits;
  std::fprintf(stderr,
               "motion (%s, limit in brackets): speed %.2f (%.2f) m/s, yaw rate %.2f (%.2f) "
               "rad/s, yaw acceleration %.2f (%.2f) rad/s^2, lateral %.2f (%.2f) and "
               "longitudinal %.2f (%.2f) m/s^2, jerk %.2f (%.2f) m/s^3, turn radius >= %.2f "
               "(%.2f) m; slowed for %d turns\n",
               out.style.c_str(), m.speed, l.speed, m.yaw_rate, l.yaw_rate, m.yaw_acceleration,
               l.yaw_acceleration, m.lateral_acceleration, l.lateral_acceleration,
               m.longitudinal_acceleration, l.longitudinal_acceleration, m.jerk, l.jerk,
               m.min_turn_radius, l.min_turn_radius, out.slowed_turns);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ealio::apps::ParseFlags(&argc, &argv,
                          "ealio_sim --scene NAME --sensor avia --duration 120 --seed 1 --out DIR\n"
                          "       ealio_sim --suite default --sequence NAME --out DIR",
                          __FILE__);
  try {
    return Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nealio_sim: error: %s\n", e.what());
    return 1;
  }
}
