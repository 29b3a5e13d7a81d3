// map.replace_range_ratio with map_update.trade_max_condition: full voxels trade far views
// for nearer ones in mode full only, and only for scans conditioned well in both blocks.
#include <vector>

#include <gtest/gtest.h>

#include "sim_fixture.h"

namespace ealio::lio {
namespace {

struct TradeRun {
  std::vector<Estimate> estimates;
  std::vector<Eigen::Vector3d> map;
};

TradeRun RunDemo(Mode mode, double ratio, double max_condition) {
  Config config = testing::SimConfig();
  ApplyMode(mode, &config.odometry);
  config.odometry.threads = 1;
  config.odometry.map.replace_range_ratio = ratio;
  config.odometry.trade_max_condition = max_condition;
  Odometry odometry(config.odometry);
  testing::FeedBag(testing::ShortDemoSequence().output.bag, config, &odometry);
  return {odometry.Poll(), odometry.map().AllPoints()};
}

bool SameRun(const TradeRun& a, const TradeRun& b) {
  if (a.estimates.size() != b.estimates.size() || a.map != b.map) return false;
  for (std::size_t i = 0; i < a.estimates.size(); ++i) {
    if (a.estimates[i].state.p_world_imu != b.estimates[i].state.p_world_imu) return false;
  }
  return true;
}

TEST(ViewTrade, FullTradesOnlyForWellConditionedScans) {
  const TradeRun off = RunDemo(Mode::kFull, 0.0, 30.0);
  ASSERT_GT(off.estimates.size(), 50u);
  // kappa is at least 1, so a bound of 1 lets no scan trade: the run is the one without.
  EXPECT_TRUE(SameRun(off, RunDemo(Mode::kFull, 2.0, 1.0)));
  // The demo's scans are well conditioned (kappa below 30): its voxels trade.
  EXPECT_FALSE(SameRun(off, RunDemo(Mode::kFull, 2.0, 30.0)));
}

TEST(ViewTrade, ModesWithoutTheGateNeverTrade) {
  for (const Mode mode : {Mode::kBaseline, Mode::kAngle}) {
    EXPECT_TRUE(SameRun(RunDemo(mode, 0.0, 30.0), RunDemo(mode, 2.0, 1e9)))
        << static_cast<int>(mode);
  }
}

}  // namespace
}  // namespace ealio::lio
