#include "lio/imu_initializer.h"

#include <random>

#include <gtest/gtest.h>

namespace ealio::lio {
namespace {

constexpr double kG = 9.80665;

TEST(ImuInitializer, LevelsATiltedStillImuAndEstimatesGyroBias) {
  const Eigen::Quaterniond q_world_imu(
      Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 1, 0).normalized()));
  const Eigen::Vector3d gyro_bias(0.002, -0.001, 0.003);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 0.01);
  ImuInitializer init(ImuInitParams{});
  std::optional<ImuInitResult> result;
  for (int k = 0; k < 1000 && !result; ++k) {
    ImuSample s;
    s.time = k / 200.0;
    s.acc = q_world_imu.conjugate() * Eigen::Vector3d(0, 0, kG) +
            Eigen::Vector3d(n(rng), n(rng), n(rng));
    s.gyro = gyro_bias + 0.1 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    result = init.Add(s);
  }
  ASSERT_TRUE(result.has_value());
  const Eigen::Vector3d up =
      result->state.q_world_imu * (q_world_imu.conjugate() * Eigen::Vector3d::UnitZ());
  EXPECT_GT(up.z(), std::cos(2e-3));
  EXPECT_LT((result->state.bias_gyro - gyro_bias).norm(), 5e-4);
}

TEST(ImuInitializer, RestartsWhileMoving) {
  ImuInitializer init(ImuInitParams{});
  for (int k = 0; k < 400; ++k) {
    ImuSample s;
    s.time = k / 200.0;
    s.acc = Eigen::Vector3d(0, 0, kG) + Eigen::Vector3d(std::sin(k * 0.3) * 2.0, 0, 0);
    EXPECT_FALSE(init.Add(s).has_value());
  }
  EXPECT_NE(init.last_rejection().find("not still"), std::string::npos);
}

TEST(ImuInitializer, AccelerationInGReadAsMetresPerSecondSquaredIsAnError) {
  ImuInitializer init(ImuInitParams{});
  try {
    for (int k = 0; k < 400; ++k)
      init.Add({k / 200.0, Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d::Zero()});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unit"), std::string::npos);
  }
}

// Metres per second squared read as g, while moving: the spread alone would say "moving"
// forever; the mean at nine times gravity names the unit instead.
TEST(ImuInitializer, MetresPerSecondSquaredReadAsGIsAnErrorEvenWhileMoving) {
  ImuInitializer init(ImuInitParams{});
  try {
    for (int k = 0; k < 400; ++k) {
      const Eigen::Vector3d acc(std::sin(k * 0.3) * 2.0, 0, kG);
      init.Add({k / 200.0, acc * kG, Eigen::Vector3d::Zero()});
    }
    FAIL() << "expected an error; last rejection: " << init.last_rejection();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("input.imu_acc_unit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ealio::lio
