#include "lio/zero_velocity.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ealio::lio {
namespace {

constexpr double kG = 9.80665;
constexpr double kRate = 200.0;  // Hz, the simulated Avia's BMI088

// 0.1 s of samples at kRate: gravity's reaction plus `extra_acc(t)`, angular rate
// `bias + extra_gyro(t)`, white noise at the BMI088's datasheet densities.
template <class Acc, class Gyro>
std::vector<ImuSample> Stream(const Eigen::Vector3d& gyro_bias, Acc extra_acc, Gyro extra_gyro,
                              std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> acc_noise(0.0, 2.0e-3 * std::sqrt(kRate));
  std::normal_distribution<double> gyro_noise(0.0, 3.0e-4 * std::sqrt(kRate));
  std::vector<ImuSample> samples;
  for (int k = 0; k <= 20; ++k) {
    ImuSample s;
    s.time = 5.0 + k / kRate;
    s.acc = Eigen::Vector3d(0, 0, kG) + extra_acc(s.time) +
            Eigen::Vector3d(acc_noise(rng), acc_noise(rng), acc_noise(rng));
    s.gyro = gyro_bias + extra_gyro(s.time) +
             Eigen::Vector3d(gyro_noise(rng), gyro_noise(rng), gyro_noise(rng));
    samples.push_back(s);
  }
  return samples;
}

const auto kNone = [](double) { return Eigen::Vector3d::Zero().eval(); };

ZeroVelocityParams Enabled() {
  ZeroVelocityParams p;
  p.enabled = true;
  return p;
}

TEST(ZeroVelocity, StillImuWithGyroBiasIsStill) {
  const Eigen::Vector3d bias(0.004, -0.003, 0.002);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto imu = Stream(bias, kNone, kNone, seed);
    const StillnessTest t = TestStillness(imu, 5.0, 5.1, bias, kG, Enabled());
    EXPECT_TRUE(t.still) << "seed " << seed << ": acc std " << t.acc_std << ", gyro std "
                         << t.gyro_std << ", rate " << t.gyro_rate;
    EXPECT_EQ(t.samples, 21);
  }
}

TEST(ZeroVelocity, SlowTurnIsNotStill) {
  // 0.05 rad/s (3 deg/s) of yaw: slower than any turn a platform drives.
  const auto yaw = [](double) { return Eigen::Vector3d(0, 0, 0.05); };
  const auto imu = Stream(Eigen::Vector3d::Zero(), kNone, yaw, 3);
  EXPECT_FALSE(TestStillness(imu, 5.0, 5.1, Eigen::Vector3d::Zero(), kG, Enabled()).still);
  // The same rate left as bias would be still: the test compares against the bias estimate.
  EXPECT_TRUE(TestStillness(imu, 5.0, 5.1, Eigen::Vector3d(0, 0, 0.05), kG, Enabled()).still);
}

TEST(ZeroVelocity, VibratingChassisIsNotStill) {
  // A wheeled robot rolling on a path: 2 mm of vertical vibration at 7 Hz and 0.1 deg of pitch
  // at 6 Hz (sim/trajectory.cc's chassis model at its smallest).
  const auto heave = [](double t) {
    const double w = 2.0 * M_PI * 7.0;
    return Eigen::Vector3d(0, 0, 0.002 * w * w * std::sin(w * t));
  };
  const auto pitch = [](double t) {
    const double w = 2.0 * M_PI * 6.0;
    return Eigen::Vector3d(0, 0.1 * M_PI / 180.0 * w * std::cos(w * t), 0);
  };
  const auto imu = Stream(Eigen::Vector3d::Zero(), heave, pitch, 4);
  const StillnessTest t = TestStillness(imu, 5.0, 5.1, Eigen::Vector3d::Zero(), kG, Enabled());
  EXPECT_FALSE(t.still);
  EXPECT_GT(t.acc_std, Enabled().max_acc_std);
}

TEST(ZeroVelocity, HardBrakingIsNotStillGentleBrakingCannotBeTold) {
  // A change of speed tilts the specific force but barely changes its magnitude: braking at
  // 2 m/s^2 reads 10.01 against 9.81 m/s^2 and the gravity test catches it; at 0.5 m/s^2 it is
  // 0.013 m/s^2 off, inside the accelerometer's own error, and a smooth, vibration-free
  // change of speed is not visible to the IMU at all. Hence zero_velocity is off by default.
  const auto brake = [](double a) { return [a](double) { return Eigen::Vector3d(-a, 0, 0); }; };
  const auto hard = Stream(Eigen::Vector3d::Zero(), brake(2.0), kNone, 5);
  EXPECT_FALSE(TestStillness(hard, 5.0, 5.1, Eigen::Vector3d::Zero(), kG, Enabled()).still);
  const auto gentle = Stream(Eigen::Vector3d::Zero(), brake(0.5), kNone, 5);
  EXPECT_TRUE(TestStillness(gentle, 5.0, 5.1, Eigen::Vector3d::Zero(), kG, Enabled()).still);
}

TEST(ZeroVelocity, TooFewSamplesAreNeverStill) {
  const auto imu = Stream(Eigen::Vector3d::Zero(), kNone, kNone, 6);
  const StillnessTest t = TestStillness(imu, 5.0, 5.02, Eigen::Vector3d::Zero(), kG, Enabled());
  EXPECT_EQ(t.samples, 5);
  EXPECT_FALSE(t.still);
}

TEST(ZeroVelocity, RejectsBadParameters) {
  ZeroVelocityParams p;
  EXPECT_NO_THROW(Validate(p));
  p.max_acc_std = -1.0;
  EXPECT_THROW(Validate(p), std::invalid_argument);
  p = ZeroVelocityParams{};
  p.velocity_sigma = std::nan("");
  EXPECT_THROW(Validate(p), std::invalid_argument);
  p = ZeroVelocityParams{};
  p.min_samples = 1;
  EXPECT_THROW(Validate(p), std::invalid_argument);
}

}  // namespace
}  // namespace ealio::lio
