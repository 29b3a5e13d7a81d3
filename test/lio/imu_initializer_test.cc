#include "lio/imu_initializer.h"

#include <algorithm>
#include <optional>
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

// A still start of `still_s` seconds, then a smooth speed-up along x (the simulator's ramp
// shape: acceleration rising from 0), with BMI088-like noise.
std::optional<ImuInitResult> StillThenMoving(const ImuInitParams& params, double still_s,
                                             double* returned_at) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> acc_noise(0.0, 0.03), gyro_noise(0.0, 0.004);
  ImuInitializer init(params);
  for (int k = 0; k < 200 * 20; ++k) {
    ImuSample s;
    s.time = k / 200.0;
    const double tau = std::max(0.0, s.time - still_s);
    const double ramp = std::min(1.0, tau / 2.0);
    s.acc = Eigen::Vector3d(0.5 * ramp * ramp * (3.0 - 2.0 * ramp), 0, kG) +
            Eigen::Vector3d(acc_noise(rng), acc_noise(rng), acc_noise(rng));
    s.gyro = Eigen::Vector3d(gyro_noise(rng), gyro_noise(rng), gyro_noise(rng));
    std::optional<ImuInitResult> result = init.Add(s);
    if (result) {
      *returned_at = s.time;
      return result;
    }
  }
  return std::nullopt;
}

TEST(ImuInitializer, AveragesTheWholeStillStartUntilMotionBegins) {
  ImuInitParams params;
  params.max_duration = 10.0;
  double returned_at = 0.0;
  const auto result = StillThenMoving(params, 3.0, &returned_at);
  ASSERT_TRUE(result.has_value());
  // The state is at the end of the last chunk (0.2 s) that was still. The ramp's first
  // tenths of a second are below the noise; by 3.5 s the platform has gained about 0.014 m/s, which
  // the onset test must have caught.
  EXPECT_LT(result->state.time, 3.5);
  EXPECT_GT(result->state.time, 2.8);
  EXPECT_GT(result->samples, 500);
  EXPECT_LT(returned_at, 3.8);
}

TEST(ImuInitializer, FixedWindowWhenMaxDurationIsTheDuration) {
  ImuInitParams params;  // the default: max_duration = duration
  double returned_at = 0.0;
  const auto result = StillThenMoving(params, 3.0, &returned_at);
  ASSERT_TRUE(result.has_value());
  EXPECT_NEAR(result->state.time, 1.0, 0.01);
  EXPECT_NEAR(returned_at, 1.0, 0.01);
}

TEST(ImuInitializer, AStillStreamEndsAtMaxDuration) {
  ImuInitParams params;
  params.max_duration = 4.0;
  double returned_at = 0.0;
  const auto result = StillThenMoving(params, 30.0, &returned_at);
  ASSERT_TRUE(result.has_value());
  EXPECT_NEAR(returned_at, 4.0, 0.25);
  // A noise-free still stream must not read rounding as motion either.
  ImuInitializer exact(params);
  std::optional<ImuInitResult> r;
  int k = 0;
  for (; k < 200 * 10 && !r; ++k) r = exact.Add({k / 200.0, {0, 0, kG}, {0, 0, 0}});
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(k / 200.0, 4.0, 0.25);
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
