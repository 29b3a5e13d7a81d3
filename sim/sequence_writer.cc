// GenerateSequence: the only file of sim/ that writes output (bag, TUM, meta.yaml).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

#include "io/bag_writer.h"
#include "io/trajectory.h"
#include "sim/lidar_simulator.h"
#include "sim/random.h"
#include "sim/scene_loader.h"
#include "sim/sequence.h"
#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

constexpr double kGtRate = 100.0;  // Hz, /gt_poses and ground_truth.tum

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << std::setprecision(10) << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

std::string Quat(const Eigen::Quaterniond& q) {
  std::ostringstream s;
  s << std::setprecision(10) << "[" << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w()
    << "]";
  return s.str();
}

// The stops as driven, in s from the start, for reporting errors before, during and after
// them; nothing when the trajectory has none, so such meta files are as they were.
void WriteStops(std::ostream& f, const Trajectory& trajectory) {
  const std::vector<StopWindow> windows = trajectory.StopWindows();
  if (windows.empty()) return;
  f << "stops:\n";
  for (size_t k = 0; k < windows.size(); ++k) {
    const StopWindow& w = windows[k];
    f << "  - {at: " << trajectory.params().stops[k].at
      << ", duration: " << trajectory.params().stops[k].duration
      << ", decel_begin: " << w.decel_begin << ", rest_begin: " << w.rest_begin
      << ", rest_end: " << w.rest_end << ", accel_end: " << w.accel_end << "}\n";
  }
}

// The driven maxima over the sequence beside the limits they were held to (see
// sim/platform_limits.h for which apply to the total motion and which to the driven one).
void WriteMotion(std::ostream& f, const SequenceOutput& out) {
  const MotionMaxima& m = out.motion;
  const PlatformLimits& l = out.limits;
  f << "motion:                # maxima over the sequence, and the platform's limits\n"
    << "  style: " << out.style << "\n  slowed_turns: " << out.slowed_turns
    << "\n  max_speed: " << m.speed << "\n  max_yaw_rate: " << m.yaw_rate
    << "\n  max_yaw_acceleration: " << m.yaw_acceleration
    << "\n  max_lateral_acceleration: " << m.lateral_acceleration
    << "\n  max_longitudinal_acceleration: " << m.longitudinal_acceleration
    << "\n  max_horizontal_acceleration: " << m.horizontal_acceleration
    << "\n  max_jerk: " << m.jerk << "\n  min_turn_radius: " << m.min_turn_radius
    << "\n  limits: {speed: " << l.speed << ", yaw_rate: " << l.yaw_rate
    << ", yaw_acceleration: " << l.yaw_acceleration
    << ", lateral_acceleration: " << l.lateral_acceleration
    << ", longitudinal_acceleration: " << l.longitudinal_acceleration << ", jerk: " << l.jerk
    << ", min_turn_radius: " << l.min_turn_radius << "}\n";
}

// T_imu_lidar for every LiDAR and IMU of the rig, what a config's extrinsics.imu_lidar takes,
// so nobody composes T_body_imu^-1 T_body_lidar by hand.
void WritePairs(std::ostream& f, const Rig& rig) {
  f << "pairs:                 # extrinsics.imu_lidar of a config for each LiDAR and IMU\n";
  for (size_t li = 0; li < rig.lidars.size(); ++li) {
    for (size_t ii = 0; ii < rig.imus.size(); ++ii) {
      const LidarMount& l = rig.lidars[li];
      const ImuMount& im = rig.imus[ii];
      const Eigen::Isometry3d T = im.T_body_imu.inverse() * l.T_body_lidar;
      const std::string config = ShippedConfig(rig, static_cast<int>(li), static_cast<int>(ii));
      f << "  - {lidar: " << l.topic << ", imu: " << im.topic
        << ", T_imu_lidar: {t: " << Vec(T.translation())
        << ", q_xyzw: " << Quat(Eigen::Quaterniond(T.linear()))
        << "}, config: " << (config.empty() ? "none" : config) << "}\n";
    }
  }
}

void WriteMeta(const std::string& path, const SequenceSpec& spec, const SceneSpec& scene,
               const Rig& rig, const std::vector<ImuSimulator>& imus, const Trajectory& trajectory,
               const SequenceOutput& out) {
  std::ofstream f(path);
  f << std::setprecision(12);
  f << "# Simulated sequence; poses in ground_truth.tum are T_world_gt, gt = " << rig.gt_frame
    << " (the body is " << rig.body_frame << ").\nname: " << spec.name << "\nscene: " << scene.name
    << "\nscene_file: " << scene.file << "\nscene_seed: " << scene.seed
    << "\ntrajectory: " << spec.trajectory << "\nsensor: " << spec.sensor
    << "\nduration: " << spec.duration << "\nseed: " << spec.seed
    << "\nnoise: " << (spec.noise ? "true" : "false") << "\ntime_offset: " << spec.time_offset
    << "\nbody_frame: " << rig.body_frame << "\nground_truth_frame: " << rig.gt_frame
    << "\nT_body_gt: {t: " << Vec(rig.T_body_gt.translation())
    << ", q_xyzw: " << Quat(Eigen::Quaterniond(rig.T_body_gt.linear()))
    << "}\ngravity: [0, 0, -9.80665]\nlidars:\n";
  for (const LidarMount& l : rig.lidars) {
    f << "  - {model: " << l.model.name << ", topic: " << l.topic << ", frame_id: " << l.frame_id
      << ", rate: " << l.model.frame_rate << ", points_per_frame: " << PointsPerFrame(l.model)
      << ", range_sigma: " << l.model.range_sigma << ", blind_range: " << l.model.blind_range
      << ", max_range: " << l.model.max_range
      << ",\n     T_body_lidar: {t: " << Vec(l.T_body_lidar.translation())
      << ", q_xyzw: " << Quat(Eigen::Quaterniond(l.T_body_lidar.linear())) << "}}\n";
  }
  f << "imus:\n";
  for (const ImuSimulator& s : imus) {
    const ImuModelParams& m = s.params();
    const ImuMount* mount = nullptr;
    for (const ImuMount& im : rig.imus) mount = im.model.name == m.name ? &im : mount;
    f << "  - {model: " << m.name << ", topic: " << mount->topic << ", rate: " << m.rate
      << ", acc_unit: " << (m.acc_scale == 1.0 ? "m/s^2" : "g") << ", gyro_noise: " << m.gyro_noise
      << ", acc_noise: " << m.acc_noise << ", gyro_bias_walk: " << m.gyro_bias_walk
      << ", acc_bias_walk: " << m.acc_bias_walk
      << ",\n     initial_bias_acc: " << Vec(s.initial_bias_acc())
      << ", initial_bias_gyro: " << Vec(s.initial_bias_gyro())
      << ",\n     final_bias_acc: " << Vec(s.bias_acc())
      << ", final_bias_gyro: " << Vec(s.bias_gyro())
      << ",\n     T_body_imu: {t: " << Vec(mount->T_body_imu.translation())
      << ", q_xyzw: " << Quat(Eigen::Quaterniond(mount->T_body_imu.linear())) << "}}\n";
  }
  WritePairs(f, rig);
  f << "scans: " << out.scans << "\npoints: " << out.points << "\nimu_samples: " << out.imu_samples
    << "\n";
  WriteStops(f, trajectory);
  WriteMotion(f, out);
  if (!f) throw SimError(path + ": cannot write");
}

// The rig's extrinsics as a ROS driver stack latches them on /tf_static: every sensor frame
// a child of the body frame, so a reader chains any LiDAR to any IMU through it.
std::vector<io::FrameTransform> RigTransforms(const Rig& rig) {
  std::vector<io::FrameTransform> out;
  for (const ImuMount& m : rig.imus) {
    if (m.frame_id != rig.body_frame) out.push_back({rig.body_frame, m.frame_id, m.T_body_imu});
  }
  for (const LidarMount& m : rig.lidars)
    out.push_back({rig.body_frame, m.frame_id, m.T_body_lidar});
  return out;
}

StampedPose ToStamped(const Eigen::Isometry3d& T, double time) {
  StampedPose p;
  p.time = time;
  p.q = Eigen::Quaterniond(T.linear()).normalized();
  p.p = T.translation();
  return p;
}

// The sequence may change the speed or the style, so the trajectory is checked again, and
// its errors name the scene file and the trajectory as the loader's do.
Trajectory BuildTrajectory(const TrajectoryParams& tp, const SceneSpec& scene,
                           const SequenceSpec& spec) {
  try {
    return Trajectory(tp, scene.terrain, MixBits(spec.seed * 7 + 1));
  } catch (const SimError& e) {
    throw SimError(scene.file + ": trajectories." + spec.trajectory + ": " +
                   TrajectoryErrorReason(e));
  }
}

}  // namespace

SequenceOutput GenerateSequence(const SequenceSpec& spec_in, const std::string& out_dir,
                                const std::string& config_dir,
                                const std::function<void(double)>& progress, io::BagFormat format) {
  SequenceSpec spec = spec_in;
  if (!(spec.duration > 0.0)) throw SimError("sequence " + spec.name + ": duration must be > 0");
  const SceneSpec scene = LoadSceneFile(ResolveSceneFile(spec.scene, config_dir));
  if (spec.trajectory.empty()) spec.trajectory = scene.trajectories.begin()->first;
  const auto it = scene.trajectories.find(spec.trajectory);
  if (it == scene.trajectories.end()) {
    throw SimError(scene.file + ": no trajectory '" + spec.trajectory + "'");
  }
  TrajectoryParams tp = it->second;
  if (spec.speed > 0.0) tp.cruise_speed = spec.speed;
  if (spec.style == "handheld") tp.style = MotionStyle::kHandheld;
  if (spec.style == "wheeled") tp.style = MotionStyle::kWheeled;
  if (!spec.style.empty() && spec.style != "handheld" && spec.style != "wheeled") {
    throw SimError("sequence " + spec.name + ": style must be wheeled or handheld");
  }
  tp.horizon = std::max(tp.horizon, spec.duration);
  const Rig rig = MakeRig(spec.sensor);
  const Trajectory trajectory = BuildTrajectory(tp, scene, spec);

  std::vector<ImuSimulator> imus;
  for (size_t i = 0; i < rig.imus.size(); ++i) {
    ImuModelParams m = rig.imus[i].model;
    m.noise = spec.noise;
    imus.emplace_back(m, rig.imus[i].T_body_imu, MixBits(spec.seed * 7 + 2 + i));
  }
  std::vector<LidarSimulator> lidars;
  for (size_t i = 0; i < rig.lidars.size(); ++i) {
    LidarModelParams m = rig.lidars[i].model;
    if (!spec.noise) m.range_sigma = 0.0;
    lidars.emplace_back(m, rig.lidars[i].T_body_lidar, MixBits(spec.seed * 7 + 5 + i));
  }

  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  SequenceOutput out;
  const char* bag_name = format == io::BagFormat::kRos2Sqlite ? "sequence"
                         : format == io::BagFormat::kRos2Mcap ? "sequence.mcap"
                                                              : "sequence.bag";
  out.bag = (fs::path(out_dir) / bag_name).string();
  out.ground_truth = (fs::path(out_dir) / "ground_truth.tum").string();
  out.meta = (fs::path(out_dir) / "meta.yaml").string();
  io::BagWriter bag(out.bag, format, io::DefaultCompression(format));
  io::TumWriter tum(out.ground_truth);
  // First, at the first stamp: the bag's start and every other message stay as they were.
  bag.WriteTransforms(io::kTfStaticTopic, RigTransforms(rig), spec.time_offset, true);

  // Merge the streams in time order: each stream's next event time; a LiDAR frame is
  // written when it is complete (at its end), stamped with its start.
  const double t_end = spec.duration;
  std::vector<std::int64_t> imu_k(imus.size(), 0), lidar_k(lidars.size(), 0);
  std::int64_t gt_k = 0;
  auto imu_time = [&](size_t i) { return imu_k[i] / imus[i].params().rate; };
  auto lidar_time = [&](size_t i) { return (lidar_k[i] + 1) / lidars[i].model().frame_rate; };
  double last_report = -1.0;
  while (true) {
    double best = std::numeric_limits<double>::infinity();
    int kind = -1;
    size_t which = 0;
    auto consider = [&](double t, int k, size_t w) {
      if (t <= t_end + 1e-9 && t < best) best = t, kind = k, which = w;
    };
    consider(gt_k / kGtRate, 0, 0);
    for (size_t i = 0; i < imus.size(); ++i) consider(imu_time(i), 1, i);
    for (size_t i = 0; i < lidars.size(); ++i) consider(lidar_time(i), 2, i);
    if (kind < 0) break;
    if (kind == 0) {
      const StampedPose p =
          ToStamped(trajectory.Pose(best) * rig.T_body_gt, best + spec.time_offset);
      bag.WritePose("/gt_poses", p, "world");
      tum.Append(p);
      ++gt_k;
    } else if (kind == 1) {
      ImuSample s = imus[which].Measure(trajectory.Evaluate(best));
      s.time += spec.time_offset;
      const ImuMount& m = rig.imus[which];
      bag.WriteImu(m.topic, s, m.frame_id, m.model.acc_scale);
      ++imu_k[which];
      ++out.imu_samples;
    } else {
      const LidarScan scan =
          lidars[which].Scan(*scene.scene, trajectory, lidar_k[which], spec.time_offset);
      const LidarMount& m = rig.lidars[which];
      if (m.model.type == LidarType::kVlp16) {
        bag.WritePointCloud2(m.topic, scan, m.frame_id);
      } else {
        bag.WriteLivox(m.topic, scan, m.frame_id);
      }
      ++lidar_k[which];
      ++out.scans;
      out.points += scan.points.size();
    }
    if (progress && best - last_report >= 0.5 && best < t_end) {
      progress(best / t_end);
      last_report = best;
    }
  }
  bag.Close();
  out.motion = MeasureMotion(trajectory, t_end);
  out.limits = trajectory.limits();
  out.style = StyleName(tp.style);
  out.slowed_turns = trajectory.SlowedTurns(t_end);
  WriteMeta(out.meta, spec, scene, rig, imus, trajectory, out);
  if (progress) progress(1.0);
  return out;
}

}  // namespace ealio::sim
