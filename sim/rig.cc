#include <string>

#include "sim/sequence.h"
#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

Eigen::Isometry3d Pose(double x, double y, double z, double qx, double qy, double qz, double qw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// BotanicGarden's calibration (calib/extrinsics/calib_chain.yaml), the same numbers as the
// shipped configs/botanic_garden_*.yaml: the Avia in its BMI088, the VLP-16 in the BMI088
// (T_bmi088_livox * T_vlp16_livox^-1) and the VLP-16 in the Xsens. The Xsens in the BMI088
// follows from the last two, so every pair of the rig agrees with the dataset's chain.
Eigen::Isometry3d AviaInBmi088() { return Pose(0.04165, 0.02326, -0.0284, 0, 0, 0, 1); }
Eigen::Isometry3d Vlp16InBmi088() {
  return Pose(-0.035251, 0.029258, 0.148908, 0.00641412, 0.005253, -0.01059233, 0.99990953);
}
Eigen::Isometry3d Vlp16InXsens() {
  return Pose(0.058487, 0.008404, 0.168916, 0.00389173, 0.00080138, -0.01264084, 0.99991221);
}
Eigen::Isometry3d XsensInBmi088() { return Vlp16InBmi088() * Vlp16InXsens().inverse(); }
// Livox Mid-360: LiDAR in its built-in IMU (Livox's published offset).
Eigen::Isometry3d Mid360InImu() { return Pose(-0.011, -0.02329, 0.04412, 0, 0, 0, 1); }
// The Avia and Mid-360 rigs' Xsens: a plausible tower layout below the Livox unit. The frozen
// suite's bags were written with it, so it stays (the estimator never reads this IMU there).
Eigen::Isometry3d XsensBelowLivox() { return Pose(-0.10, 0.0, -0.15, 0, 0, 0, 1); }

ImuMount LivoxImu(const Eigen::Isometry3d& T) { return {Bmi088(), T, "/livox/imu", "livox_imu"}; }
ImuMount Xsens(const Eigen::Isometry3d& T) { return {XsensMti680g(), T, "/imu/data", "xsens"}; }
LidarMount Vlp16(const Eigen::Isometry3d& T) {
  return {Vlp16Model(), T, "/velodyne_points", "velodyne"};
}

// BotanicGarden's ground truth is of the VLP-16 frame; the other rigs' is of the body.
void GroundTruthOfVlp16(Rig* rig) {
  rig->gt_frame = "velodyne";
  rig->T_body_gt = rig->lidars.back().T_body_lidar;
}

}  // namespace

Rig MakeRig(const std::string& sensor) {
  Rig rig;
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  if (sensor == "avia") {
    rig.body_frame = rig.gt_frame = "livox_imu";
    rig.imus = {LivoxImu(I), Xsens(XsensBelowLivox())};
    rig.lidars.push_back({AviaModel(), AviaInBmi088(), "/livox/lidar", "livox_frame"});
  } else if (sensor == "avia+vlp16") {
    rig.body_frame = "livox_imu";
    rig.imus = {LivoxImu(I), Xsens(XsensInBmi088())};
    rig.lidars.push_back({AviaModel(), AviaInBmi088(), "/livox/lidar", "livox_frame"});
    rig.lidars.push_back(Vlp16(Vlp16InBmi088()));
    GroundTruthOfVlp16(&rig);
  } else if (sensor == "mid360") {
    rig.body_frame = rig.gt_frame = "livox_imu";
    rig.imus = {LivoxImu(I), Xsens(XsensBelowLivox())};
    rig.lidars.push_back({Mid360Model(), Mid360InImu(), "/livox/lidar", "livox_frame"});
  } else if (sensor == "vlp16") {
    rig.body_frame = "xsens";
    rig.imus = {Xsens(I), LivoxImu(XsensInBmi088().inverse())};
    rig.lidars.push_back(Vlp16(Vlp16InXsens()));
    GroundTruthOfVlp16(&rig);
  } else {
    throw SimError("unknown sensor '" + sensor + "' (known: avia, mid360, vlp16, avia+vlp16)");
  }
  return rig;
}

// BotanicGarden's configs on its rigs (whose ground truth is the VLP-16's), the generic
// Livox ones elsewhere.
std::string ShippedConfig(const Rig& rig, int lidar_index, int imu_index) {
  const LidarMount& lidar = rig.lidars[lidar_index];
  const ImuMount& imu = rig.imus[imu_index];
  const bool botanic = rig.gt_frame == "velodyne";
  if (imu.topic == "/imu/data" && lidar.model.name == "vlp16" && botanic) {
    return "config/botanic_garden_vlp16.yaml";
  }
  if (imu.topic != "/livox/imu") return "";
  if (lidar.model.name == "avia") {
    return botanic ? "config/botanic_garden_avia.yaml" : "config/sim_avia.yaml";
  }
  if (lidar.model.name == "mid360") return "config/mid360.yaml";
  return "";
}

std::vector<ShippedPair> ShippedPairs(const Rig& rig) {
  std::vector<ShippedPair> out;
  for (size_t l = 0; l < rig.lidars.size(); ++l) {
    for (size_t i = 0; i < rig.imus.size(); ++i) {
      const std::string config = ShippedConfig(rig, static_cast<int>(l), static_cast<int>(i));
      if (!config.empty()) out.push_back({static_cast<int>(l), static_cast<int>(i), config});
    }
  }
  return out;
}

}  // namespace ealio::sim
