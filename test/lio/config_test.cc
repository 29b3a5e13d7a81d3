#include "lio/config.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace ealio::lio {
namespace {

std::string ConfigDir() { return std::string(EALIO_SOURCE_DIR) + "/config"; }

// The keys every configuration must have, for texts that test one section.
const char* kRequired =
    "input: {lidar_topic: /livox/lidar, imu_topic: /livox/imu, imu_acc_unit: g}\n"
    "extrinsics:\n  imu_lidar: {translation: [0, 0, 0], rotation: [0, 0, 0, 1]}\n";

std::string SimAviaText() {
  std::ifstream in(ConfigDir() + "/sim_avia.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// sim_avia.yaml with the line of `key` (indented, under its section) set to `value`.
std::string SimAviaWith(const std::string& section, const std::string& key,
                        const std::string& value) {
  std::string text = SimAviaText();
  const size_t at = text.find("\n  " + key + ":", text.find("\n" + section + ":"));
  EXPECT_NE(at, std::string::npos) << section << "." << key;
  const size_t end = text.find('\n', at + 1);
  text.replace(at, end - at, "\n  " + key + ": " + value);
  return text;
}

// Every shipped sensor and dataset configuration loads with no unknown key.
TEST(Config, EveryShippedConfigLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(ConfigDir())) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadConfig(entry.path().string())) << entry.path();
    ++loaded;
  }
  EXPECT_GE(loaded, 1);
}

TEST(Config, SimAviaValues) {
  const Config c = LoadConfig(ConfigDir() + "/sim_avia.yaml");
  EXPECT_EQ(c.input.lidar_topic, "/livox/lidar");
  EXPECT_DOUBLE_EQ(c.input.imu_acc_scale, io::kStandardGravity);
  EXPECT_NEAR(c.odometry.T_imu_lidar.translation().x(), 0.04165, 1e-12);
  EXPECT_EQ(c.odometry.estimator.mode, Mode::kFull);
  EXPECT_EQ(c.odometry.map_update.mode, degeneracy::MapUpdateMode::kDegeneracyAware);
}

TEST(Config, ModeSwitchesTheDependentParts) {
  Config c = ParseConfig(std::string(kRequired) + "estimator:\n  mode: baseline\n", "t.yaml");
  EXPECT_EQ(c.odometry.estimator.mode, Mode::kBaseline);
  EXPECT_EQ(c.odometry.map_update.mode, degeneracy::MapUpdateMode::kPlain);
}

void ExpectError(const std::string& yaml, const std::string& needle) {
  try {
    ParseConfig(yaml, "bad.yaml");
    FAIL() << "no error for: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

TEST(Config, BadInputNamesTheKeyAndFile) {
  ExpectError("estimator:\n  windw_size: 3\n", "estimator.windw_size");
  ExpectError("estimator:\n  window_size: three\n", "estimator.window_size");
  ExpectError("estimator:\n  mode: fastest\n", "estimator.mode");
  ExpectError("input:\n  imu_acc_unit: furlongs\n", "input.imu_acc_unit");
  ExpectError("extrinsics:\n  imu_lidar:\n    rotation: [0, 0, 1]\n",
              "extrinsics.imu_lidar.rotation");
  ExpectError("normals:\n  radii: 0.5\n", "normals.radii");
  EXPECT_THROW(LoadConfig("/nonexistent/config.yaml"), ConfigError);
}

// Values out of range are named with the file and the key at load, before any scan.
TEST(Config, OutOfRangeValuesNameTheKeyAndFile) {
  struct Case {
    const char* section;
    const char* key;
    const char* value;
  };
  for (const Case& c : {Case{"preprocess", "voxel_size", "-0.5"}, Case{"imu", "gravity", "0"},
                        Case{"imu", "acc_noise", "-1.0"}, Case{"degeneracy", "alpha", "2.0"},
                        Case{"estimator", "solver_iterations", "0"},
                        Case{"estimator", "window_size", "-3"}, Case{"map", "capacity", "1"},
                        Case{"guard", "max_speed", "0"}, Case{"input", "lidar_topic", "\"\""}}) {
    const std::string key = std::string(c.section) + "." + c.key;
    ExpectError(SimAviaWith(c.section, c.key, c.value), "key '" + key + "'");
  }
}

// A key that is given twice would lose one of its values without a word.
TEST(Config, DuplicateKeysAreErrors) {
  ExpectError(std::string(kRequired) + "estimator:\n  window_size: 2\n  window_size: 3\n",
              "key 'estimator.window_size' appears twice");
  ExpectError(std::string(kRequired) + "guard: {enabled: true}\nguard: {enabled: false}\n",
              "key 'guard' appears twice");
}

// Keys without a safe default are required: a missing extrinsic is not the identity.
TEST(Config, RequiredKeysAreRequired) {
  std::string text = SimAviaText();
  const size_t at = text.find("  imu_lidar:");
  text.erase(at, text.find("  imu_gt:") - at);
  ExpectError(text, "missing required key 'extrinsics.imu_lidar.translation'");
  const Config c = LoadConfig(ConfigDir() + "/sim_avia.yaml");
  EXPECT_TRUE(c.has_imu_gt);
}

// An empty file or a directory is not a configuration of defaults.
TEST(Config, EmptyFileOrDirectoryIsAnError) {
  const std::string dir = std::string(EALIO_BINARY_DIR) + "/test_config_tmp";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/empty.yaml").close();
  for (const auto& [path, needle] :
       {std::pair{dir + "/empty.yaml", "has no keys"}, {dir, "is a directory"}}) {
    try {
      LoadConfig(path);
      ADD_FAILURE() << path << " loaded";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace ealio::lio
