#include <string>

#include "sim/sequence.h"
#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

Eigen::Isometry3d Translation(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// BotanicGarden's Avia -> BMI088 extrinsic (rotation identity).
Eigen::Isometry3d AviaInImu() { return Translation(0.04165, 0.02326, -0.0284); }
// Livox Mid-360: LiDAR in its built-in IMU (Livox's published offset).
Eigen::Isometry3d Mid360InImu() { return Translation(-0.011, -0.02329, 0.04412); }
// The simulated rig's Xsens and VLP-16 placement relative to the Livox unit: a plausible
// layout of BotanicGarden's sensor tower (the Xsens below the Avia, the VLP-16 above),
// identity rotations. Not the dataset's calibration, which is not needed here.
Eigen::Isometry3d XsensInLivoxImu() { return Translation(-0.10, 0.0, -0.15); }
Eigen::Isometry3d Vlp16InXsens() { return Translation(0.0, 0.0, 0.45); }

ImuMount LivoxImu(const Eigen::Isometry3d& T) { return {Bmi088(), T, "/livox/imu", "livox_imu"}; }
ImuMount Xsens(const Eigen::Isometry3d& T) { return {XsensMti680g(), T, "/imu/data", "xsens"}; }

}  // namespace

Rig MakeRig(const std::string& sensor) {
  Rig rig;
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  if (sensor == "avia" || sensor == "avia+vlp16") {
    rig.body_frame = "livox_imu";
    rig.imus = {LivoxImu(I), Xsens(XsensInLivoxImu())};
    rig.lidars.push_back({AviaModel(), AviaInImu(), "/livox/lidar", "livox_frame"});
    if (sensor == "avia+vlp16") {
      rig.lidars.push_back(
          {Vlp16Model(), XsensInLivoxImu() * Vlp16InXsens(), "/velodyne_points", "velodyne"});
    }
  } else if (sensor == "mid360") {
    rig.body_frame = "livox_imu";
    rig.imus = {LivoxImu(I), Xsens(XsensInLivoxImu())};
    rig.lidars.push_back({Mid360Model(), Mid360InImu(), "/livox/lidar", "livox_frame"});
  } else if (sensor == "vlp16") {
    rig.body_frame = "xsens";
    rig.imus = {Xsens(I), LivoxImu(XsensInLivoxImu().inverse())};
    rig.lidars.push_back({Vlp16Model(), Vlp16InXsens(), "/velodyne_points", "velodyne"});
  } else {
    throw SimError("unknown sensor '" + sensor + "' (known: avia, mid360, vlp16, avia+vlp16)");
  }
  return rig;
}

}  // namespace ealio::sim
