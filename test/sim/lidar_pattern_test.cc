#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "sim/constants.h"
#include "sim/lidar_model.h"
#include "sim/lidar_simulator.h"

namespace ealio::sim {
namespace {

double Azimuth(const Eigen::Vector3d& d) { return RadToDeg(std::atan2(d.y(), d.x())); }
double Elevation(const Eigen::Vector3d& d) {
  return RadToDeg(std::atan2(d.z(), std::hypot(d.x(), d.y())));
}

TEST(AviaPattern, CountAndFieldOfView) {
  const LidarModelParams m = AviaModel();
  ASSERT_EQ(PointsPerFrame(m), 24000);
  std::set<int> lines;
  for (std::int64_t i = 0; i < PointsPerFrame(m); ++i) {
    const Beam b = BeamOf(m, 3, i);
    EXPECT_NEAR(b.dir.norm(), 1.0, 1e-12);
    EXPECT_LE(std::abs(Azimuth(b.dir)), 35.2 + 1e-9);
    EXPECT_LE(std::abs(Elevation(b.dir)), 38.6 + 1e-9);
    lines.insert(b.line);
  }
  EXPECT_EQ(lines.size(), 6u);
  EXPECT_EQ(*lines.rbegin(), 5);
}

// The rosette does not repeat: the fraction of 0.5-degree cells of the field of view that
// hold a point grows with integration time.
TEST(AviaPattern, CoverageGrowsWithIntegrationTime) {
  const LidarModelParams m = AviaModel();
  auto coverage = [&](int frames) {
    std::set<std::pair<int, int>> cells;
    for (int f = 0; f < frames; ++f) {
      for (std::int64_t i = 0; i < PointsPerFrame(m); ++i) {
        const Beam b = BeamOf(m, f, i);
        cells.insert({static_cast<int>(std::floor(Azimuth(b.dir) / 0.5)),
                      static_cast<int>(std::floor(Elevation(b.dir) / 0.5))});
      }
    }
    return cells.size() / (70.4 * 77.2 / 0.25);
  };
  const double c01 = coverage(1), c1 = coverage(10);
  EXPECT_LT(c01, 0.8 * c1);
  EXPECT_GT(c1, 0.5);
}

class PatternTiming : public ::testing::TestWithParam<const char*> {};

TEST_P(PatternTiming, TimesIncreaseAndSpanTheFrame) {
  const LidarModelParams m = LidarPresetByName(GetParam());
  const std::int64_t n = PointsPerFrame(m);
  const double period = 1.0 / m.frame_rate;
  const int frame = 7;
  double prev = -1.0;
  for (std::int64_t i = 0; i < n; ++i) {
    const Beam b = BeamOf(m, frame, i);
    EXPECT_GT(b.time, prev);
    EXPECT_GE(b.time, frame * period - 1e-12);
    EXPECT_LT(b.time, (frame + 1) * period);
    EXPECT_LE(Elevation(b.dir), m.fov_up + 1e-9);
    EXPECT_GE(Elevation(b.dir), m.fov_down - 1e-9);
    prev = b.time;
  }
  EXPECT_GT(BeamOf(m, frame, n - 1).time - BeamOf(m, frame, 0).time, 0.98 * period);
}

INSTANTIATE_TEST_SUITE_P(Sim, PatternTiming, ::testing::Values("avia", "mid360", "vlp16"));

TEST(LidarModels, PresetsAndUnknown) {
  EXPECT_EQ(PointsPerFrame(Vlp16Model()) % 16, 0);
  EXPECT_NEAR(PointsPerFrame(Mid360Model()), 20000, 1);
  EXPECT_THROW(LidarPresetByName("os1"), std::runtime_error);
  LidarModelParams bad = AviaModel();
  bad.max_range = 0.5;
  EXPECT_THROW(LidarSimulator(bad, Eigen::Isometry3d::Identity(), 1), std::runtime_error);
}

// A fast-moving sensor in front of a wall: each point, put back into the world with the
// pose at its own time, lies on the wall; with the frame-start pose it does not (the frame
// carries motion distortion).
TEST(LidarSimulator, EachRayCastFromThePoseAtItsTime) {
  Scene scene;
  scene.AddBox({15, 0, 0}, {1, 200, 200}, 0.0, {0.8, 1.0});  // wall face at x = 14.5
  scene.Build();
  TrajectoryParams tp;
  tp.waypoints = {{-400, -3}, {0, -3}, {400, -3}, {406, -2}, {408, 0},  {406, 2},
                  {400, 3},   {0, 3},  {-400, 3}, {-406, 2}, {-408, 0}, {-406, -2}};
  tp.start_distance = 395.0;  // on the leg heading +x, towards the wall
  tp.cruise_speed = 2.0;      // the wheeled platform's top speed, reached as fast as it may
  tp.static_duration = 2.0;
  tp.accel_duration = 1.5;
  tp.speed_variation = 0.0;
  const Trajectory traj(tp, TerrainParams(), 1);
  LidarModelParams m = AviaModel();
  m.range_sigma = 0.0;
  m.dropout = 0.0;
  LidarSimulator lidar(m, Eigen::Isometry3d::Identity(), 1);
  const LidarScan scan = lidar.Scan(scene, traj, 40, 100.0);  // t = 4.0 s: moving
  ASSERT_GT(scan.points.size(), 10000u);
  EXPECT_DOUBLE_EQ(scan.time_begin, 104.0);
  double worst_own = 0.0, worst_start = 0.0;
  const Eigen::Isometry3d T_start = traj.Pose(4.0);
  for (const LidarPoint& p : scan.points) {
    const Eigen::Vector3d q = p.p_lidar.cast<double>();
    worst_own = std::max(worst_own, std::abs((traj.Pose(p.time - 100.0) * q).x() - 14.5));
    worst_start = std::max(worst_start, std::abs((T_start * q).x() - 14.5));
  }
  EXPECT_LT(worst_own, 1e-4);    // float storage of the point
  EXPECT_GT(worst_start, 0.15);  // ~2 m/s * 0.1 s
}

}  // namespace
}  // namespace ealio::sim
