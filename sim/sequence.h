// A simulated sequence: which scene, trajectory, sensors, duration and seed, and the sensor
// rig (LiDARs and IMUs with their extrinsics in the body frame).
//
// The body frame, whose motion the trajectory defines and whose pose is the ground truth,
// is the IMU that the LiDAR extrinsic refers to: the Avia's (and Mid-360's) built-in IMU
// for the Livox sensors (published on /livox/imu, in g), the Xsens MTi-680G (/imu/data) for
// a VLP-16 alone. With Avia + VLP-16 the body is the Avia's IMU. The ground truth is of the
// body, except on the BotanicGarden rigs (avia+vlp16, vlp16), whose extrinsics are the
// dataset's calibration and whose ground truth is, as the dataset's, of the VLP-16 frame.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "io/bag_writer.h"
#include "sim/imu_model.h"
#include "sim/lidar_model.h"
#include "sim/platform_limits.h"

namespace ealio::sim {

struct SequenceSpec {
  std::string name;                   // e.g. "garden_paths"
  std::string scene;                  // scene name or .yaml path
  std::string trajectory;             // a trajectory of the scene; empty: its first (by name)
  std::string sensor = "avia";        // avia | mid360 | vlp16 | avia+vlp16
  double duration = 60.0;             // s, including the static start
  std::uint64_t seed = 1;             // sensor noise and vibration
  double speed = 0.0;                 // m/s; > 0 overrides the trajectory's cruise speed
  std::string style;                  // wheeled | handheld; empty: the trajectory's own
  bool noise = true;                  // false: exact IMU, no range noise (tests)
  int difficulty = 0;                 // suite grade, 1 (easy) .. 7 (severe)
  std::string why;                    // one sentence: why this sequence is degenerate
  double time_offset = 1666000000.0;  // s, added to every stamp (bags carry epoch times)
};

struct LidarMount {
  LidarModelParams model;
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  std::string topic;     // /livox/lidar or /velodyne_points
  std::string frame_id;  // livox_frame, velodyne
};

struct ImuMount {
  ImuModelParams model;
  Eigen::Isometry3d T_body_imu = Eigen::Isometry3d::Identity();
  std::string topic;  // /livox/imu or /imu/data
  std::string frame_id;
};

struct Rig {
  std::string body_frame;  // the IMU whose frame is the body: "livox_imu" or "xsens"
  std::string gt_frame;    // the frame whose pose is the ground truth: the body or "velodyne"
  Eigen::Isometry3d T_body_gt = Eigen::Isometry3d::Identity();
  std::vector<LidarMount> lidars;
  std::vector<ImuMount> imus;
};

// The rig of a sensor choice with BotanicGarden's topics and extrinsics (Avia -> BMI088
// R = I, t = [0.04165, 0.02326, -0.0284] m; avia+vlp16 and vlp16 the dataset's whole chain).
// Throws SimError for an unknown sensor.
Rig MakeRig(const std::string& sensor);

// A LiDAR and an IMU of a rig that a shipped config runs unchanged: its topics, units,
// extrinsics.imu_lidar and extrinsics.imu_gt are the rig's (a test holds the two together).
struct ShippedPair {
  int lidar = 0, imu = 0;  // indices into Rig::lidars and Rig::imus
  std::string config;      // relative to the source tree: "config/botanic_garden_vlp16.yaml"
};
std::vector<ShippedPair> ShippedPairs(const Rig& rig);
// The shipped config of the pair (lidar, imu) of the rig, or "" when none runs it.
std::string ShippedConfig(const Rig& rig, int lidar, int imu);

struct SequenceOutput {
  std::string bag;           // DIR/sequence.bag (rosbag2: DIR/sequence/ or DIR/sequence.mcap)
  std::string ground_truth;  // DIR/ground_truth.tum, T_world_gt (Rig::gt_frame)
  std::string meta;          // DIR/meta.yaml
  std::uint64_t scans = 0, points = 0, imu_samples = 0;
  MotionMaxima motion;    // what the ground truth reaches, also in meta.yaml
  PlatformLimits limits;  // what it was held to
  std::string style;      // wheeled | handheld
  int slowed_turns = 0;   // how often the platform slowed for a turn
};

// Generates the sequence into `out_dir` (created if missing). `progress(fraction)` is called
// now and then. `config_dir` locates the scene by name. The bag is written in `format`
// with that format's default compression; every format holds the same messages. Throws
// SimError (bad spec or scene) or io::IoError (cannot write).
SequenceOutput GenerateSequence(const SequenceSpec& spec, const std::string& out_dir,
                                const std::string& config_dir,
                                const std::function<void(double)>& progress = nullptr,
                                io::BagFormat format = io::BagFormat::kRos1);

}  // namespace ealio::sim
