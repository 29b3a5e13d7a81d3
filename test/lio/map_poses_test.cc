// Odometry::SetMapPoses: the map is laid at the poses a source gives, in the source's own
// world frame, instead of at the estimates.
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim_fixture.h"

namespace ealio::lio {
namespace {

struct MapPosesRun {
  std::vector<Estimate> estimates;
  std::size_t map_points = 0;
};

MapPosesRun RunDemo(const Odometry::PoseSource& source, Config config = testing::SimConfig()) {
  Odometry odometry(config.odometry);
  if (source) odometry.SetMapPoses(source);
  testing::FeedBag(testing::ShortDemoSequence().output.bag, config, &odometry);
  return {odometry.Poll(), odometry.map().AllPoints().size()};
}

// The estimates of a run as a pose source, each put through `G` (the source's own world).
Odometry::PoseSource EstimatesAsSource(const std::vector<Estimate>& estimates,
                                       const Eigen::Isometry3d& G) {
  std::map<double, Eigen::Isometry3d> poses;
  for (const Estimate& e : estimates) poses[e.time] = G * e.state.Pose();
  return [poses](double t) -> std::optional<Eigen::Isometry3d> {
    const auto it = poses.find(t);
    if (it == poses.end()) return std::nullopt;
    return it->second;
  };
}

void ExpectSameTrajectory(const MapPosesRun& a, const MapPosesRun& b) {
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (std::size_t i = 0; i < a.estimates.size(); ++i) {
    const NavState& x = a.estimates[i].state;
    const NavState& y = b.estimates[i].state;
    EXPECT_LT((x.p_world_imu - y.p_world_imu).norm(), 1e-6) << "scan " << i;
    EXPECT_LT(x.q_world_imu.angularDistance(y.q_world_imu), 1e-6) << "scan " << i;
  }
  EXPECT_EQ(a.map_points, b.map_points);
}

// Given the poses the odometry would lay the map at anyway, in a world of its own (shifted
// and turned), the run is the same: the source's world is tied to the estimator's at the
// first scan, so only the poses relative to it count.
TEST(MapPoses, TheEstimatesInAnotherWorldChangeNothing) {
  const MapPosesRun plain = RunDemo(nullptr);
  ASSERT_GT(plain.estimates.size(), 50u);
  Eigen::Isometry3d G = Eigen::Isometry3d::Identity();
  G.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()).matrix();
  G.translation() = Eigen::Vector3d(12.0, -5.0, 2.0);
  ExpectSameTrajectory(plain, RunDemo(EstimatesAsSource(plain.estimates, G)));
}

// The map follows the source, not the estimates: every scan after the first, laid 200 m away,
// puts its points into voxels there (all but the few a hash collision replaced).
TEST(MapPoses, TheMapIsLaidAtTheSourcesPoses) {
  Config config = testing::SimConfig();
  config.odometry.keep_scan_points = true;
  const MapPosesRun plain = RunDemo(nullptr, config);
  const double t_first = plain.estimates.front().time;
  const Eigen::Isometry3d T_first = plain.estimates.front().state.Pose();
  const Eigen::Isometry3d far = Eigen::Translation3d(200.0, 0.0, 0.0) * T_first;
  Odometry odometry(config.odometry);
  odometry.SetMapPoses([&](double t) { return t == t_first ? T_first : far; });
  int laid_far = 0;
  std::size_t points = 0;
  std::size_t points_far = 0;
  odometry.SetCallback([&](const Estimate& e) {
    if (e.time == t_first || !e.inserted) return;
    ++laid_far;
    points += e.points_imu.size();
    for (const Eigen::Vector3d& p : e.points_imu) {
      points_far += odometry.map().FindPoint(far * p) != nullptr;
    }
  });
  testing::FeedBag(testing::ShortDemoSequence().output.bag, config, &odometry);
  EXPECT_GE(laid_far, 10);  // then the voxels at `far` are full: the same place each time
  EXPECT_GT(points_far, 0.99 * points) << points_far << " of " << points;
}

// A scan the source has no pose for stops the odometry with an error that says so.
TEST(MapPoses, AScanWithoutAPoseIsAnError) {
  const MapPosesRun plain = RunDemo(nullptr);
  std::vector<Estimate> first_half(plain.estimates.begin(),
                                   plain.estimates.begin() + plain.estimates.size() / 2);
  const Config config = testing::SimConfig();
  Odometry odometry(config.odometry);
  odometry.SetMapPoses(EstimatesAsSource(first_half, Eigen::Isometry3d::Identity()));
  try {
    testing::FeedBag(testing::ShortDemoSequence().output.bag, config, &odometry);
    FAIL() << "no error";
  } catch (const OdometryError& e) {
    EXPECT_NE(std::string(e.what()).find("map poses"), std::string::npos) << e.what();
  }
  EXPECT_EQ(odometry.Poll().size(), first_half.size());
}

}  // namespace
}  // namespace ealio::lio
