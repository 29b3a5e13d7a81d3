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

// Every key of every shipped config says what it is: a comment on its line (the config is
// the documentation a user edits). Sections (a key with nothing after it) are exempt.
TEST(Config, EveryShippedKeyIsCommented) {
  for (const auto& entry : std::filesystem::directory_iterator(ConfigDir())) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    int line_no = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      const size_t first = line.find_first_not_of(' ');
      if (first == std::string::npos || line[first] == '#' || line[first] == '-') continue;
      const size_t colon = line.find(':');
      if (colon == std::string::npos) continue;
      const size_t value = line.find_first_not_of(' ', colon + 1);
      if (value == std::string::npos || line[value] == '#') continue;  // a section
      EXPECT_NE(line.find(" # ", colon), std::string::npos)
          << entry.path().filename().string() << ":" << line_no << ": '" << line
          << "' has no comment";
    }
  }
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

// FAST-LIO and iG-LIO users write 3x3 matrices and m/s^2; both are accepted.
TEST(Config, RotationsAsMatricesAndUnitsAsWritten) {
  const std::string t = "translation: [0.1, 0.2, 0.3]";
  const Config q = ParseConfig(
      "input: {lidar_topic: /l, imu_topic: /i, imu_acc_unit: m/s^2}\n"
      "extrinsics:\n  imu_lidar: {" +
          t + ", rotation: [0, 0, 0.7071068, 0.7071068]}\n",
      "q.yaml");
  const Config m = ParseConfig(
      "input: {lidar_topic: /l, imu_topic: /i, imu_acc_unit: m/s2}\n"
      "extrinsics:\n  imu_lidar: {" +
          t + ", rotation: [0, -1, 0, 1, 0, 0, 0, 0, 1]}\n",
      "m.yaml");
  EXPECT_DOUBLE_EQ(q.input.imu_acc_scale, 1.0);
  EXPECT_DOUBLE_EQ(m.input.imu_acc_scale, 1.0);
  EXPECT_LT((q.odometry.T_imu_lidar.matrix() - m.odometry.T_imu_lidar.matrix()).norm(), 1e-6);
  EXPECT_NEAR(m.odometry.T_imu_lidar.linear()(1, 0), 1.0, 1e-12);  // row-major
  ExpectError("extrinsics:\n  imu_lidar:\n    rotation: [1, 0, 0, 0, 1, 0, 0, 0, 2]\n",
              "not a rotation matrix");
  ExpectError("extrinsics:\n  imu_lidar:\n    rotation: [1, 0, 0, 0, 1, 0, 0, 0, -1]\n",
              "not a rotation matrix");  // a reflection
}

// A driver with its own per-point time field: input.point_time custom, its field and scale.
TEST(Config, CustomPointTimeNeedsItsField) {
  const Config c = ParseConfig(
      "input: {lidar_topic: /l, imu_topic: /i, imu_acc_unit: g, point_time: custom,\n"
      "        point_time_field: stamp_us, point_time_scale: 1.0e-6}\n"
      "extrinsics:\n  imu_lidar: {translation: [0, 0, 0], rotation: [0, 0, 0, 1]}\n",
      "c.yaml");
  EXPECT_EQ(c.input.cloud.time, io::TimeConvention::kCustom);
  EXPECT_EQ(c.input.cloud.time_field, "stamp_us");
  EXPECT_DOUBLE_EQ(c.input.cloud.time_scale, 1e-6);
  EXPECT_FALSE(c.input.cloud.time_absolute);
  ExpectError(SimAviaWith("input", "point_time", "custom"), "input.point_time_field");
  ExpectError(SimAviaWith("input", "point_time_scale", "0"), "input.point_time_scale");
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
  for (const Case& c :
       {Case{"preprocess", "voxel_size", "-0.5"}, Case{"preprocess", "max_line_jitter", "-0.1"},
        Case{"imu", "gravity", "0"}, Case{"imu", "acc_noise", "-1.0"},
        Case{"degeneracy", "alpha", "2.0"}, Case{"estimator", "solver_iterations", "0"},
        Case{"estimator", "window_size", "-3"}, Case{"map", "capacity", "1"},
        Case{"map", "replace_range_ratio", "0.5"}, Case{"guard", "max_speed", "0"},
        Case{"input", "lidar_topic", "\"\""}, Case{"input", "lidar_time_offset", "1.5"},
        Case{"correspondence", "range_sigma", "-0.02"}}) {
    const std::string key = std::string(c.section) + "." + c.key;
    ExpectError(SimAviaWith(c.section, c.key, c.value), "key '" + key + "'");
  }
  std::string text = SimAviaText();
  text.replace(text.find("threads: 0"), 10, "threads: -2");
  ExpectError(text, "key 'threads' is -2, it must be >= 0");
  EXPECT_EQ(LoadConfig(ConfigDir() + "/sim_avia.yaml").odometry.threads, 0);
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
