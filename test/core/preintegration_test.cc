#include "core/preintegration.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/so3.h"

namespace ealio {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

ImuNoiseParams NoNoise() {
  ImuNoiseParams n;
  n.acc_noise = n.gyro_noise = n.acc_bias_walk = n.gyro_bias_walk = 1e-12;
  return n;
}

// Constant angular velocity w about z and constant body acceleration a = (ax, 0, az):
// the body-frame acceleration rotated into the start frame is (ax cos wt, ax sin wt, az),
// which integrates in closed form.
TEST(Preintegration, MatchesClosedFormForConstantRates) {
  const double w = 0.7, ax = 1.3, az = -0.4, h = 1.0 / 400.0;
  const int steps = 4000;
  const double T = steps * h;
  const Vector3d bias_acc(0.05, -0.02, 0.1), bias_gyro(0.003, -0.001, 0.002);
  Preintegration pre(bias_acc, bias_gyro, NoNoise());
  for (int k = 0; k < steps; ++k) {
    pre.IntegrateMeasurement(h, Vector3d(ax, 0.0, az) + bias_acc, Vector3d(0, 0, w) + bias_gyro);
  }
  const Vector3d dv(ax * std::sin(w * T) / w, ax * (1.0 - std::cos(w * T)) / w, az * T);
  const Vector3d dp(ax * (1.0 - std::cos(w * T)) / (w * w),
                    ax * (T / w - std::sin(w * T) / (w * w)), 0.5 * az * T * T);
  const Matrix3d dR = Eigen::AngleAxisd(w * T, Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(pre.delta_t(), T, 1e-12);
  EXPECT_LT((pre.delta_v() - dv).norm(), 1e-9);
  EXPECT_LT((pre.delta_p() - dp).norm(), 1e-9);
  EXPECT_LT(so3::Log(pre.delta_q().toRotationMatrix().transpose() * dR).norm(), 1e-9);
}

// A smoothly varying, rotating motion for the tests below.
std::vector<ImuSample> WavySamples(double duration, double rate) {
  std::vector<ImuSample> out;
  for (int k = 0; k * (1.0 / rate) <= duration + 1e-12; ++k) {
    const double t = k / rate;
    out.push_back({t, Vector3d(0.5 * std::sin(2 * t), 9.7 + 0.3 * std::cos(3 * t), 0.2 * t),
                   Vector3d(0.3 * std::cos(t), -0.2 + 0.1 * std::sin(4 * t), 0.9)});
  }
  return out;
}

Preintegration Integrate(const std::vector<ImuSample>& s, const Vector3d& ba, const Vector3d& bg,
                         const ImuNoiseParams& noise = ImuNoiseParams()) {
  Preintegration pre(ba, bg, noise);
  pre.IntegrateSamples(s, s.front().time, s.back().time);
  return pre;
}

TEST(Preintegration, BiasJacobiansMatchFiniteDifferences) {
  const auto samples = WavySamples(1.0, 400.0);
  const Vector3d ba(0.1, -0.05, 0.02), bg(0.01, 0.02, -0.01);
  const Preintegration pre = Integrate(samples, ba, bg);
  const double eps = 1e-6;
  Matrix3d dp_dba, dp_dbg, dv_dba, dv_dbg, dR_dbg;
  for (int k = 0; k < 3; ++k) {
    const Vector3d e = Vector3d::Unit(k) * eps;
    const Preintegration ap = Integrate(samples, ba + e, bg), am = Integrate(samples, ba - e, bg);
    const Preintegration gp = Integrate(samples, ba, bg + e), gm = Integrate(samples, ba, bg - e);
    dp_dba.col(k) = (ap.delta_p() - am.delta_p()) / (2 * eps);
    dv_dba.col(k) = (ap.delta_v() - am.delta_v()) / (2 * eps);
    dp_dbg.col(k) = (gp.delta_p() - gm.delta_p()) / (2 * eps);
    dv_dbg.col(k) = (gp.delta_v() - gm.delta_v()) / (2 * eps);
    dR_dbg.col(k) = so3::LogQuat(gm.delta_q().conjugate() * gp.delta_q()) / (2 * eps);
  }
  // Relative errors: the analytic Jacobians drop terms of relative order (h |w|)^2 ~ 1e-5.
  auto rel = [](const Matrix3d& a, const Matrix3d& b) { return (a - b).norm() / b.norm(); };
  EXPECT_LT(rel(pre.dp_dba(), dp_dba), 1e-6);
  EXPECT_LT(rel(pre.dv_dba(), dv_dba), 1e-6);
  EXPECT_LT(rel(pre.dR_dbg(), dR_dbg), 1e-6);
  EXPECT_LT(rel(pre.dv_dbg(), dv_dbg), 1e-4);
  EXPECT_LT(rel(pre.dp_dbg(), dp_dbg), 1e-4);
}

TEST(Preintegration, FirstOrderBiasCorrectionApproximatesReintegration) {
  const auto samples = WavySamples(0.5, 200.0);
  const Vector3d ba = Vector3d::Zero(), bg = Vector3d::Zero();
  const Vector3d dba(0.02, -0.01, 0.015), dbg(0.002, -0.003, 0.001);
  Preintegration pre = Integrate(samples, ba, bg);
  const Preintegration exact = Integrate(samples, ba + dba, bg + dbg);
  // Error of a first-order model is second order in the bias change: ~1e-5 here.
  EXPECT_LT((pre.CorrectedDeltaV(ba + dba, bg + dbg) - exact.delta_v()).norm(), 2e-5);
  EXPECT_LT((pre.CorrectedDeltaP(ba + dba, bg + dbg) - exact.delta_p()).norm(), 2e-5);
  EXPECT_LT(so3::LogQuat(pre.CorrectedDeltaQ(bg + dbg).conjugate() * exact.delta_q()).norm(), 1e-6);
  // Without correction the error is first order, far larger.
  EXPECT_GT((pre.delta_v() - exact.delta_v()).norm(), 1e-3);
  // Repropagation reproduces a fresh integration exactly.
  pre.Repropagate(ba + dba, bg + dbg);
  EXPECT_LT((pre.delta_p() - exact.delta_p()).norm(), 1e-12);
}

TEST(Preintegration, PredictAndResidualAgree) {
  const auto samples = WavySamples(0.3, 400.0);
  const Preintegration pre = Integrate(samples, Vector3d(0.01, 0, 0), Vector3d(0, 0.001, 0));
  NavState i;
  i.q_world_imu = so3::ExpQuat(Vector3d(0.1, -0.2, 0.3));
  i.p_world_imu = Vector3d(1, 2, 3);
  i.v_world = Vector3d(0.5, -0.2, 0.1);
  i.bias_acc = Vector3d(0.01, 0, 0);
  i.bias_gyro = Vector3d(0, 0.001, 0);
  const NavState j = pre.Predict(i);
  EXPECT_LT(pre.Residual(i, j).norm(), 1e-12);
  NavState moved = j;
  moved.p_world_imu.x() += 0.1;
  EXPECT_NEAR(pre.Residual(i, moved).segment<3>(kPreP).norm(), 0.1, 1e-12);
}

TEST(Preintegration, RejectsBadInput) {
  Preintegration pre(Vector3d::Zero(), Vector3d::Zero(), ImuNoiseParams());
  EXPECT_THROW(pre.IntegrateMeasurement(-0.01, Vector3d::Zero(), Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(pre.IntegrateMeasurement(0.01, Vector3d(NAN, 0, 0), Vector3d::Zero()),
               std::invalid_argument);
  const auto samples = WavySamples(0.1, 100.0);
  EXPECT_THROW(pre.IntegrateSamples(samples, -1.0, 0.05), std::invalid_argument);
  EXPECT_THROW(pre.IntegrateSamples(samples, 0.0, 0.5), std::invalid_argument);
}

// Noise large enough for a Monte Carlo run of 2,000 integrations to measure its covariance.
ImuNoiseParams MonteCarloNoise() {
  ImuNoiseParams noise;
  noise.acc_noise = 0.05;
  noise.gyro_noise = 0.005;
  noise.acc_bias_walk = 0.05;
  noise.gyro_bias_walk = 0.005;
  return noise;
}

// The propagated covariance against the sample covariance of the residual-convention errors
// [dp_nominal - dp_noisy, Log(dR_noisy^T dR_nominal), dv_nominal - dv_noisy, b_end - b_start]
// over noisy re-integrations with white noise and bias random walks.
TEST(Preintegration, CovarianceMatchesMonteCarlo) {
  const ImuNoiseParams noise = MonteCarloNoise();
  const double h = 0.01;
  const int steps = 50, runs = 2000;
  const auto truth = WavySamples(steps * h, 1.0 / h);
  auto measure = [&](int k) { return truth[k]; };  // held constant over step k

  Preintegration nominal(Vector3d::Zero(), Vector3d::Zero(), noise);
  for (int k = 0; k < steps; ++k) nominal.IntegrateMeasurement(h, measure(k).acc, measure(k).gyro);

  std::mt19937_64 rng(42);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto randn = [&]() { return Vector3d(n01(rng), n01(rng), n01(rng)); };
  std::vector<Vector15d> errors;
  for (int r = 0; r < runs; ++r) {
    Preintegration noisy(Vector3d::Zero(), Vector3d::Zero(), noise);
    Vector3d ba = Vector3d::Zero(), bg = Vector3d::Zero();
    for (int k = 0; k < steps; ++k) {
      const Vector3d acc = measure(k).acc + ba + randn() * noise.acc_noise / std::sqrt(h);
      const Vector3d gyro = measure(k).gyro + bg + randn() * noise.gyro_noise / std::sqrt(h);
      noisy.IntegrateMeasurement(h, acc, gyro);
      ba += randn() * noise.acc_bias_walk * std::sqrt(h);
      bg += randn() * noise.gyro_bias_walk * std::sqrt(h);
    }
    Vector15d e;
    e << nominal.delta_p() - noisy.delta_p(),
        so3::LogQuat(noisy.delta_q().conjugate() * nominal.delta_q()),
        nominal.delta_v() - noisy.delta_v(), ba, bg;
    errors.push_back(e);
  }
  Vector15d mean = Vector15d::Zero();
  for (const auto& e : errors) mean += e / runs;
  Matrix15d mc = Matrix15d::Zero();
  for (const auto& e : errors) mc += (e - mean) * (e - mean).transpose() / (runs - 1);

  const Matrix15d& model = nominal.covariance();
  // Compare in correlation units: sampling error of each entry is ~1/sqrt(runs) = 0.022.
  for (int i = 0; i < 15; ++i) {
    EXPECT_NEAR(mc(i, i) / model(i, i), 1.0, 0.15) << "variance " << i;
    for (int j = 0; j < 15; ++j) {
      const double scale = std::sqrt(model(i, i) * model(j, j));
      EXPECT_NEAR(mc(i, j) / scale, model(i, j) / scale, 0.12) << "entry " << i << "," << j;
    }
  }
}

// A lower accelerometer noise along a direction of the start frame, turning with the body:
// the model covariance agrees with Monte Carlo runs whose noise is shaped the same way.
TEST(Preintegration, ShapedAccelerometerNoiseMatchesMonteCarlo) {
  const ImuNoiseParams noise = MonteCarloNoise();
  AccNoiseShape shape;
  shape.directions = {Vector3d(1, 1, 0).normalized()};
  shape.scale = 0.3;
  const double h = 0.01;
  const int steps = 50, runs = 2000;
  const auto truth = WavySamples(steps * h, 1.0 / h);

  Preintegration nominal(Vector3d::Zero(), Vector3d::Zero(), noise, shape);
  for (int k = 0; k < steps; ++k) nominal.IntegrateMeasurement(h, truth[k].acc, truth[k].gyro);

  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto randn = [&]() { return Vector3d(n01(rng), n01(rng), n01(rng)); };
  Matrix3d mc_vv = Matrix3d::Zero();
  Vector3d mean = Vector3d::Zero();
  std::vector<Vector3d> errors;
  for (int r = 0; r < runs; ++r) {
    Preintegration noisy(Vector3d::Zero(), Vector3d::Zero(), noise);
    for (int k = 0; k < steps; ++k) {
      const Vector3d d = noisy.delta_q().conjugate() * shape.directions[0];  // this step's body
      Vector3d n = randn();
      n -= (1.0 - shape.scale) * d.dot(n) * d;
      noisy.IntegrateMeasurement(h, truth[k].acc + n * noise.acc_noise / std::sqrt(h),
                                 truth[k].gyro);
    }
    errors.push_back(nominal.delta_v() - noisy.delta_v());
    mean += errors.back() / runs;
  }
  for (const Vector3d& e : errors) mc_vv += (e - mean) * (e - mean).transpose() / (runs - 1);
  // Only the accelerometer noise was simulated: the velocity block's share of it.
  Preintegration unshaped(Vector3d::Zero(), Vector3d::Zero(), noise);
  for (int k = 0; k < steps; ++k) unshaped.IntegrateMeasurement(h, truth[k].acc, truth[k].gyro);
  ImuNoiseParams acc_only = noise;
  acc_only.gyro_noise = acc_only.acc_bias_walk = acc_only.gyro_bias_walk = 1e-12;
  Preintegration model(Vector3d::Zero(), Vector3d::Zero(), acc_only, shape);
  for (int k = 0; k < steps; ++k) model.IntegrateMeasurement(h, truth[k].acc, truth[k].gyro);
  const Matrix3d P = model.covariance().block<3, 3>(kPreV, kPreV);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mc_vv(i, i) / P(i, i), 1.0, 0.15) << "variance " << i;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(mc_vv(i, j) / std::sqrt(P(i, i) * P(j, j)),
                  P(i, j) / std::sqrt(P(i, i) * P(j, j)), 0.12);
    }
  }
  // Along the direction the velocity is known better than without the shape; across, alike.
  const Vector3d d = shape.directions[0], across = Vector3d(1, -1, 0).normalized();
  const Matrix3d U = unshaped.covariance().block<3, 3>(kPreV, kPreV);
  const Matrix3d S = nominal.covariance().block<3, 3>(kPreV, kPreV);
  EXPECT_LT(d.dot(S * d), 0.5 * d.dot(U * d));
  EXPECT_NEAR(across.dot(S * across) / across.dot(U * across), 1.0, 0.2);
}

TEST(Preintegration, AnInactiveShapeChangesNoBit) {
  const ImuNoiseParams noise;
  AccNoiseShape scale_one;
  scale_one.directions = {Vector3d::UnitX()};
  const auto samples = WavySamples(0.2, 200.0);
  Preintegration a(Vector3d::Zero(), Vector3d::Zero(), noise);
  Preintegration b(Vector3d::Zero(), Vector3d::Zero(), noise, scale_one);
  for (const ImuSample& s : samples) {
    a.IntegrateMeasurement(0.005, s.acc, s.gyro);
    b.IntegrateMeasurement(0.005, s.acc, s.gyro);
  }
  EXPECT_TRUE((a.covariance().array() == b.covariance().array()).all());
}

}  // namespace
}  // namespace ealio
