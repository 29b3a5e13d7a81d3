// map.pcd dates every point by the scan that inserted it: the run writer's count of scans
// that touched the map follows the map's own stamps scan by scan.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "io/pcd.h"
#include "lio/run_writer.h"
#include "sim_fixture.h"

namespace ealio::lio {
namespace {

bool TouchedTheMap(const Estimate& e) {
  const degeneracy::ScanDegeneracyReport& d = e.degeneracy;
  return d.voxels_created + d.voxels_updated + d.voxels_replaced + d.voxels_refused > 0;
}

TEST(MapStamps, EveryMapPointCarriesTheEndTimeOfAnInsertingScan) {
  const testing::SimSequence& seq = testing::ShortDemoSequence();
  const Config config = testing::SimConfig();
  const std::string dir =
      std::string(EALIO_BINARY_DIR) + "/test_data/map_stamps_" + std::to_string(::getpid());
  Odometry odometry(config.odometry);
  RunWriter writer(dir, RunInfo{seq.output.bag, "sim_avia.yaml", "full", "imu", 1, {}, ""},
                   Eigen::Isometry3d::Identity());
  std::uint32_t touched = 0;
  int out_of_step = 0;
  std::set<double> inserting;
  odometry.SetCallback([&](const Estimate& e) {
    writer.Add(e);
    if (TouchedTheMap(e)) ++touched;
    if (odometry.map().stamps() != touched) ++out_of_step;
    if (e.inserted) inserting.insert(e.time);
  });
  testing::FeedBag(seq.output.bag, config, &odometry);
  writer.WriteMap(odometry.map());
  EXPECT_EQ(out_of_step, 0);
  EXPECT_GT(touched, 20u);

  const std::vector<io::PcdPoint> map = io::ReadPcd(dir + "/map.pcd");
  ASSERT_GT(map.size(), 1000u);
  std::set<double> times;
  for (const io::PcdPoint& q : map) {
    ASSERT_TRUE(std::isfinite(q.time));
    EXPECT_EQ(inserting.count(q.time), 1u) << q.time;
    times.insert(q.time);
  }
  EXPECT_GT(times.size(), 10u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ealio::lio
