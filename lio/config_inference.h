// The configuration of a run, completed from the bag: without a config file, the sensor keys
// are inferred from the bag (lio/sensor_inference.h) and every other key comes from the
// shipped config of the matching sensor; with a file that leaves sensor keys out, only those
// are inferred. The result is a complete file, config_used.yaml, and the run reads exactly
// that file, so passing it back with --config repeats the run.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "lio/config.h"

namespace ealio::lio {

struct InferenceRequest {
  std::string bag;
  std::string config;       // the user's config file; "" for none
  std::string lidar_topic;  // chosen on the command line; "" to keep the config's or infer
  std::string imu_topic;
  // Keys the command line sets (dotted key, YAML text), over everything else.
  std::vector<std::pair<std::string, std::string>> overrides;
  std::string config_dir;  // the shipped configs (io::ShippedConfigDir())
};

struct InferredKey {
  std::string key;
  std::string value;  // YAML text
  std::string why;
};

struct ResolvedConfig {
  Config config;                      // config_used.yaml as read back
  std::string yaml;                   // config_used.yaml
  std::vector<InferredKey> inferred;  // in the file's order
  std::vector<std::string> warnings;  // to print and count: a guessed extrinsic, a TF gap
  std::string base;                   // where the keys not inferred come from

  std::vector<std::string> InferredKeys() const;
};

// Throws ConfigError (a bad config or override, or what the bag cannot tell: no IMU, an
// accelerometer unit near neither g nor m/s^2) and io::IoError (a bad bag).
ResolvedConfig ResolveConfig(const InferenceRequest& request);

// The inferred keys and the warnings in one block for the run's start, "" when nothing was
// inferred.
std::string DescribeInference(const ResolvedConfig& resolved);

// The keys ealio_run infers when a config leaves them out.
const std::vector<std::string>& InferableKeys();

}  // namespace ealio::lio
