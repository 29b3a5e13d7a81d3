#include "lio/config.h"

#include <filesystem>

#include <gtest/gtest.h>

namespace ealio::lio {
namespace {

std::string ConfigDir() { return std::string(EALIO_SOURCE_DIR) + "/config"; }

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
  Config c = ParseConfig("estimator:\n  mode: baseline\n", "t.yaml");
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

}  // namespace
}  // namespace ealio::lio
