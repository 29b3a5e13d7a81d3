// The rules that read a sensor setup off a bag (io::BagProbe): which LiDAR and IMU topics,
// the LiDAR's kind and per-point time, the accelerometer's unit and the LiDAR's pose in the
// IMU frame. Each answer says why, for the run's start block and config_used.yaml.
// Rules (README, "Running without a configuration"):
// - LiDAR: the LiDAR topic (CustomMsg v1/v2, PointCloud2) with the most messages in the
//   probed window; ties go to a CustomMsg, then to the first name.
// - IMU: an IMU in the chosen LiDAR's namespace (/livox/imu beside /livox/lidar: the
//   LiDAR's built-in IMU, on its clock and with a factory extrinsic); otherwise, and among
//   several there, the highest rate; ties go to more messages, then to the first name.
// - Kind: a Livox layout (CustomMsg, or PointCloud2 with tag and line fields) whose first
//   scan has points behind the sensor (x < 0) is a Mid-360, otherwise an Avia; any other
//   PointCloud2 is a spinning LiDAR (Velodyne-like).
// - Unit: the median |a| of the first second: within 25 % of 1 is g, of 9.80665 m/s^2.
// - Extrinsic: the chain of /tf_static (then /tf) transforms from the IMU's frame_id to
//   the LiDAR's; else the factory extrinsic of a Livox LiDAR's built-in IMU; else identity.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "io/bag_probe.h"

namespace ealio::lio {

enum class LidarKind { kAvia, kMid360, kSpinning };

struct TopicChoice {
  const io::ProbedTopic* topic = nullptr;
  std::string why;
};

// Each throws ConfigError naming the bag when there is nothing to choose, or when `wanted`
// (a topic the caller asks for; "" to choose) is not a topic of that kind in the bag.
TopicChoice ChooseLidar(const io::BagProbe& probe, const std::string& wanted);
TopicChoice ChooseImu(const io::BagProbe& probe, const std::string& lidar_topic,
                      const std::string& wanted);
// Whether the bag has a sensor_msgs/Imu topic with messages in the probed window.
bool HasImu(const io::BagProbe& probe);

// Whether `imu` sits in the namespace of a Livox `lidar`: its built-in IMU.
bool IsBuiltInImu(const io::ProbedTopic& lidar, const io::ProbedTopic& imu);

LidarKind KindOf(const io::ProbedTopic& lidar);
const char* KindName(LidarKind kind);  // "Livox Avia", "Livox Mid-360", "spinning LiDAR"

// "g" or "m/s2", with the reason; throws ConfigError when |a| is near neither.
struct UnitChoice {
  std::string unit;
  std::string why;
};
UnitChoice InferAccUnit(const io::BagProbe& probe, const io::ProbedTopic& imu);

// T_imu_lidar from the bag's transforms; nullopt (with the reason in *why, and a warning in
// *warning when the bag has transforms that do not join the two frames) when it has none.
std::optional<Eigen::Isometry3d> ExtrinsicFromTf(const io::BagProbe& probe,
                                                 const io::ProbedTopic& lidar,
                                                 const io::ProbedTopic& imu, std::string* why,
                                                 std::string* warning);

}  // namespace ealio::lio
