// The configuration file: the one place where YAML becomes the modules' parameter structs.
// Every key is documented in config/*.yaml; an unknown or duplicated key, a missing required
// key (the topics, the IMU unit, the LiDAR extrinsic), a value of the wrong type or out of its
// range is a ConfigError naming the key and the file.
#pragma once

#include <string>
#include <vector>

#include "io/bag_reader.h"
#include "lio/odometry_params.h"
#include "lio/yaml_reader.h"

namespace ealio::lio {

struct Config {
  std::string name;  // config.name, for reports
  io::BagReaderParams input;
  // Ground truth of another frame than the IMU (BotanicGarden: the VLP-16): T_imu_gt.
  Eigen::Isometry3d T_imu_gt = Eigen::Isometry3d::Identity();
  bool has_imu_gt = false;  // extrinsics.imu_gt given: without it there is no gt frame
  OdometryParams odometry;
};

// The keys without a safe default (the topics, the IMU unit, the LiDAR extrinsic): a file
// must give them unless `require_sensor_keys` is false, which leaves their defaults for the
// caller to replace (ealio_run infers them from the bag, lio/config_inference.h).
const std::vector<std::string>& SensorKeys();

// Throws ConfigError.
Config LoadConfig(const std::string& path, bool require_sensor_keys = true);
// The same from YAML text (tests); `name` stands for the file in messages.
Config ParseConfig(const std::string& text, const std::string& name,
                   bool require_sensor_keys = true);

// "baseline", "angle" or "full"; throws ConfigError otherwise.
Mode ParseMode(const std::string& name);

}  // namespace ealio::lio
