#include "lio/zero_velocity.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sim/constants.h"
#include "sim/imu_model.h"
#include "sim/trajectory.h"

namespace ealio::lio {
namespace {

constexpr double kG = 9.80665;
// What the stream's IMU reads at rest: level, no accelerometer bias.
const Eigen::Vector3d kRest(0, 0, kG);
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

// The reading of a state at rest with gyroscope bias `gyro`, reading `force`, at `speed`.
RestReading Rest(const Eigen::Vector3d& gyro, const Eigen::Vector3d& force, double speed = 0.0) {
  RestReading r;
  r.gyro = gyro;
  r.specific_force = force;
  r.speed = speed;
  return r;
}

ZeroVelocityParams Enabled() {
  ZeroVelocityParams p;
  p.enabled = true;
  return p;
}

TEST(ZeroVelocity, StillImuWithGyroBiasIsStill) {
  const Eigen::Vector3d bias(0.004, -0.003, 0.002);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto imu = Stream(bias, kNone, kNone, seed);
    const StillnessTest t = TestStillness(imu, 5.0, 5.1, Rest(bias, kRest), Enabled());
    EXPECT_TRUE(t.still) << "seed " << seed << ": acc std " << t.acc_std << ", gyro std "
                         << t.gyro_std << ", rate " << t.gyro_rate;
    EXPECT_EQ(t.samples, 21);
  }
}

TEST(ZeroVelocity, SlowTurnIsNotStill) {
  // 0.05 rad/s (3 deg/s) of yaw: slower than any turn a platform drives.
  const auto yaw = [](double) { return Eigen::Vector3d(0, 0, 0.05); };
  const auto imu = Stream(Eigen::Vector3d::Zero(), kNone, yaw, 3);
  EXPECT_FALSE(TestStillness(imu, 5.0, 5.1, Rest(Eigen::Vector3d::Zero(), kRest), Enabled()).still);
  // The same rate left as bias would be still: the test compares against the bias estimate.
  EXPECT_TRUE(
      TestStillness(imu, 5.0, 5.1, Rest(Eigen::Vector3d(0, 0, 0.05), kRest), Enabled()).still);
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
  const StillnessTest t =
      TestStillness(imu, 5.0, 5.1, Rest(Eigen::Vector3d::Zero(), kRest), Enabled());
  EXPECT_FALSE(t.still);
  EXPECT_GT(t.acc_std, Enabled().max_acc_std);
}

TEST(ZeroVelocity, BrakingIsNotStillEvenGently) {
  // A change of speed tilts the specific force but barely changes its magnitude: braking at
  // 0.5 m/s^2 moves it by 0.013 m/s^2, inside the accelerometer's own error, but its direction
  // by 0.5 m/s^2 against what rest reads at the state's attitude.
  const auto brake = [](double a) { return [a](double) { return Eigen::Vector3d(-a, 0, 0); }; };
  for (const double a : {2.0, 0.5, 0.1}) {
    const auto imu = Stream(Eigen::Vector3d::Zero(), brake(a), kNone, 5);
    const StillnessTest t =
        TestStillness(imu, 5.0, 5.1, Rest(Eigen::Vector3d::Zero(), kRest), Enabled());
    EXPECT_FALSE(t.still) << a << " m/s^2";
    EXPECT_NEAR(t.horizontal_deviation, a, 0.02);
  }
  // The last instants of a smooth stop, 0.02 m/s^2, are below the accelerometer's error over
  // a scan and pass for rest: the speed left is millimetres a second.
  const auto imu = Stream(Eigen::Vector3d::Zero(), brake(0.02), kNone, 5);
  EXPECT_TRUE(TestStillness(imu, 5.0, 5.1, Rest(Eigen::Vector3d::Zero(), kRest), Enabled()).still);
}

TEST(ZeroVelocity, RestIsJudgedAtTheStatesAttitudeAndBias) {
  // The platform at rest on a 10 deg slope, with an accelerometer bias: still against the
  // state's attitude and bias, not against a level one.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  const Eigen::Vector3d gravity(0, 0, -kG);
  const Eigen::Vector3d bias(0.03, -0.02, 0.05);
  NavState state;
  state.q_world_imu = q;
  state.bias_acc = bias;
  const Eigen::Vector3d rest = RestReadingOf(state, gravity).specific_force;
  const double a = 10.0 * M_PI / 180.0;
  EXPECT_LT((rest - Eigen::Vector3d(-kG * std::sin(a), 0, kG * std::cos(a)) - bias).norm(), 1e-12);
  const auto sloped = [&](double) { return (rest - kRest).eval(); };
  const auto imu = Stream(Eigen::Vector3d::Zero(), sloped, kNone, 7);
  EXPECT_TRUE(TestStillness(imu, 5.0, 5.1, Rest(Eigen::Vector3d::Zero(), rest), Enabled()).still);
  EXPECT_FALSE(TestStillness(imu, 5.0, 5.1, Rest(Eigen::Vector3d::Zero(), kRest), Enabled()).still);
}

TEST(ZeroVelocity, ASmoothDriveAtConstantSpeedIsNotStill) {
  // At constant speed on smooth ground the IMU reads what rest reads; only the state's speed,
  // which followed the deceleration a stop needs, tells them apart.
  const auto imu = Stream(Eigen::Vector3d::Zero(), kNone, kNone, 8);
  EXPECT_FALSE(
      TestStillness(imu, 5.0, 5.1, Rest(Eigen::Vector3d::Zero(), kRest, 1.0), Enabled()).still);
  EXPECT_TRUE(
      TestStillness(imu, 5.0, 5.1, Rest(Eigen::Vector3d::Zero(), kRest, 0.05), Enabled()).still);
}

// A drive with a 10 s stop, without vibration (the hardest case: a smooth cruise reads like
// rest), the BMI088 simulated with its noise and biases, the state exact: every scan at rest
// is called still, and no scan is while the platform moves faster than 1 cm/s. Without
// the direction of the force and the speed, the ramps' ends and the cruise passed for rest.
TEST(ZeroVelocity, OnADriveOnlyTheStopIsStill) {
  sim::TrajectoryParams p;
  p.waypoints = {{0, 0}, {40, 0}, {80, 0}, {120, 0}, {124, 6}, {120, 12}, {0, 12}, {-4, 6}};
  p.vibration_height = 0.0;
  p.vibration_angle = 0.0;
  p.stops.push_back({50.0, 10.0});
  const sim::Trajectory drive(p, sim::TerrainParams(), 5);
  const sim::StopWindow w = drive.StopWindows().at(0);
  sim::ImuSimulator imu(sim::Bmi088(), Eigen::Isometry3d::Identity(), 3);
  std::vector<ImuSample> samples;
  const double dt = 1.0 / imu.params().rate;
  for (double t = 0.0; t < w.accel_end + 20.0; t += dt)
    samples.push_back(imu.Measure(drive.Evaluate(t)));
  ZeroVelocityParams blind = Enabled();  // the force's magnitude alone, any speed
  blind.max_horizontal_deviation = 1e9;
  blind.max_speed = 1e9;
  const Eigen::Vector3d gravity(0, 0, -sim::kGravity);
  int at_rest = 0, still_at_rest = 0, blind_moving = 0;
  for (double t0 = p.static_duration + p.accel_duration; t0 + 0.1 < samples.back().time;
       t0 += 0.1) {
    const sim::Kinematics k = drive.Evaluate(t0 + 0.1);
    NavState state;
    state.q_world_imu = k.q_world_body;
    state.v_world = k.v_world;
    state.bias_acc = imu.bias_acc();
    state.bias_gyro = imu.bias_gyro();
    const RestReading rest = RestReadingOf(state, gravity);
    const bool still = TestStillness(samples, t0, t0 + 0.1, rest, Enabled()).still;
    const double speed = std::max(drive.Evaluate(t0).v_world.norm(), k.v_world.norm());
    if (still) {
      EXPECT_LT(speed, 0.01) << t0;
    }
    if (t0 >= w.rest_begin && t0 + 0.1 <= w.rest_end) {
      ++at_rest;
      still_at_rest += still;
    }
    if (speed > 0.05 && TestStillness(samples, t0, t0 + 0.1, rest, blind).still) ++blind_moving;
  }
  EXPECT_EQ(at_rest, 99);
  EXPECT_EQ(still_at_rest, at_rest);
  EXPECT_GT(blind_moving, 100);
}

TEST(ZeroVelocity, TooFewSamplesAreNeverStill) {
  const auto imu = Stream(Eigen::Vector3d::Zero(), kNone, kNone, 6);
  const StillnessTest t =
      TestStillness(imu, 5.0, 5.02, Rest(Eigen::Vector3d::Zero(), kRest), Enabled());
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
  p = ZeroVelocityParams{};
  p.max_horizontal_deviation = 0.0;
  EXPECT_THROW(Validate(p), std::invalid_argument);
  p = ZeroVelocityParams{};
  p.max_speed = -0.1;
  EXPECT_THROW(Validate(p), std::invalid_argument);
}

}  // namespace
}  // namespace ealio::lio
