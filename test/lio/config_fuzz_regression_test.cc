// Configuration texts fuzz_config (fuzz/) found to crash, hang or load wrongly: each is now a
// ConfigError that names the file and, where there is one, the key.
#include <string>

#include <gtest/gtest.h>

#include "lio/config.h"

namespace ealio::lio {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseConfig(yaml, "fuzz.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(loaded)";
}

// A key that is a list or a map threw yaml-cpp's TypedBadConversion past the loader, which
// promises ConfigError only.
TEST(ConfigFuzzRegression, KeyThatIsNotANameIsAConfigError) {
  EXPECT_EQ(ErrorOf("{[1]: 2}\n"), "fuzz.yaml: a top-level key is a list or a map, not a name");
  EXPECT_EQ(ErrorOf("input:\n  ? [a, b]\n  : 1\n"),
            "fuzz.yaml: a key under 'input' is a list or a map, not a name");
  EXPECT_EQ(ErrorOf("estimator:\n  {mode: full}: 3\n"),
            "fuzz.yaml: a key under 'estimator' is a list or a map, not a name");
}

// An alias to the map that holds it (`a: &x {b: *x}`) made the unknown-key check recurse
// until the stack overflowed; aliases of aliases made it take exponential time.
TEST(ConfigFuzzRegression, SelfContainingOrExplodingAliasesAreConfigErrors) {
  EXPECT_EQ(ErrorOf("a: &x {b: *x}\n"),
            "fuzz.yaml: key 'a.b.b.b.b.b.b.b.b.b.b.b.b.b.b.b' is "
            "nested too deeply");
  std::string exploding = "l0: &a0 {x: 1, y: 1}\n";
  for (int i = 1; i < 40; ++i) {
    exploding += "l" + std::to_string(i) + ": &a" + std::to_string(i) + " {x: *a" +
                 std::to_string(i - 1) + ", y: *a" + std::to_string(i - 1) + "}\n";
  }
  EXPECT_EQ(ErrorOf(exploding), "fuzz.yaml: more keys than a configuration has");
  // A real alias, the way YAML users share a block, still loads.
  const Config c = ParseConfig(
      "input: {lidar_topic: /livox/lidar, imu_topic: /livox/imu, imu_acc_unit: g}\n"
      "extrinsics:\n  imu_lidar: &t {translation: [1, 2, 3], rotation: [0, 0, 0, 1]}\n"
      "  imu_gt: *t\n",
      "alias.yaml");
  EXPECT_EQ(c.T_imu_gt.translation().z(), 3.0);
}

// .nan and .inf are YAML numbers: a NaN rotation passed the unit-quaternion check (NaN
// compares false) and a NaN or infinite translation loaded as is.
TEST(ConfigFuzzRegression, NonFiniteNumbersAreConfigErrors) {
  EXPECT_EQ(ErrorOf("extrinsics:\n  imu_lidar:\n    rotation: [.nan, 0, 0, 1]\n"),
            "fuzz.yaml: key 'extrinsics.imu_lidar.rotation' must be a list of finite numbers");
  EXPECT_EQ(ErrorOf("extrinsics:\n  imu_gt:\n    translation: [.inf, 0, 0]\n"),
            "fuzz.yaml: key 'extrinsics.imu_gt.translation' must be a list of finite numbers");
  EXPECT_EQ(ErrorOf("imu:\n  acc_noise: -.inf\n"),
            "fuzz.yaml: key 'imu.acc_noise' must be a finite number");
  EXPECT_EQ(ErrorOf("map_update:\n  beta: .NaN\n"),
            "fuzz.yaml: key 'map_update.beta' must be a finite number");
}

}  // namespace
}  // namespace ealio::lio
