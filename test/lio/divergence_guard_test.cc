#include "lio/divergence_guard.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ealio::lio {
namespace {

NavState Moving() {
  NavState s;
  s.p_world_imu = Eigen::Vector3d(10, -3, 1);
  s.q_world_imu = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  s.v_world = Eigen::Vector3d(1.2, 0.3, 0);
  s.bias_acc = Eigen::Vector3d(0.1, -0.05, 0.02);
  s.bias_gyro = Eigen::Vector3d(0.003, 0, -0.002);
  return s;
}

TEST(DivergenceGuard, TrustsAPlausibleSolve) {
  DivergenceGuard guard{GuardParams()};
  NavState solved = Moving();
  solved.p_world_imu.x() += 0.3;  // a LiDAR correction of 30 cm
  EXPECT_FALSE(guard.Check(Moving(), solved, true).diverged());
}

TEST(DivergenceGuard, NamesEachBoundThatIsExceeded) {
  const GuardParams p;
  auto reason = [&](auto edit) {
    DivergenceGuard guard(p);
    NavState s = Moving();
    edit(&s);
    return guard.Check(Moving(), s, true).reason;
  };
  EXPECT_EQ(reason([](NavState* s) { s->v_world.x() = 31; }), DivergenceReason::kSpeed);
  EXPECT_EQ(reason([](NavState* s) { s->bias_acc.z() = 1.5; }), DivergenceReason::kAccBias);
  EXPECT_EQ(reason([](NavState* s) { s->bias_gyro.y() = -0.3; }), DivergenceReason::kGyroBias);
  EXPECT_EQ(reason([](NavState* s) { s->p_world_imu.y() += 1.5; }), DivergenceReason::kJump);
  EXPECT_EQ(reason([](NavState* s) {
              s->q_world_imu = s->q_world_imu * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX());
            }),
            DivergenceReason::kJump);
  EXPECT_EQ(reason([](NavState* s) { s->v_world.x() = NAN; }), DivergenceReason::kNonFinite);
}

TEST(DivergenceGuard, ReportsTheValueAgainstItsBound) {
  DivergenceGuard guard{GuardParams()};
  NavState s = Moving();
  s.v_world = Eigen::Vector3d(40, 0, 0);
  const GuardVerdict v = guard.Check(Moving(), s, true);
  EXPECT_NE(v.detail.find("40"), std::string::npos) << v.detail;
  EXPECT_NE(v.detail.find("30"), std::string::npos) << v.detail;
  EXPECT_STREQ(ToString(v.reason), "speed");
}

TEST(DivergenceGuard, CountsConsecutiveSolverFailuresOnly) {
  GuardParams p;
  p.max_solver_failures = 3;
  DivergenceGuard guard(p);
  EXPECT_FALSE(guard.Check(Moving(), Moving(), false).diverged());
  EXPECT_FALSE(guard.Check(Moving(), Moving(), false).diverged());
  EXPECT_FALSE(guard.Check(Moving(), Moving(), true).diverged());  // the count restarts
  EXPECT_FALSE(guard.Check(Moving(), Moving(), false).diverged());
  EXPECT_FALSE(guard.Check(Moving(), Moving(), false).diverged());
  EXPECT_EQ(guard.Check(Moving(), Moving(), false).reason, DivergenceReason::kSolverFailures);
}

TEST(DivergenceGuard, DisabledTrustsEverything) {
  GuardParams p;
  p.enabled = false;
  DivergenceGuard guard(p);
  NavState s = Moving();
  s.v_world.x() = 1e6;
  EXPECT_FALSE(guard.Check(Moving(), s, false).diverged());
}

TEST(DivergenceGuard, RejectsNonPositiveBounds) {
  GuardParams p;
  p.max_speed = 0;
  EXPECT_THROW(DivergenceGuard{p}, std::invalid_argument);
}

}  // namespace
}  // namespace ealio::lio
