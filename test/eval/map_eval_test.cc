#include "eval/map_eval.h"

#include <cmath>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "eval/eval_error.h"
#include "io/io_error.h"
#include "sim/lidar_simulator.h"
#include "sim/scene_loader.h"
#include "sim/sequence.h"
#include "sim/surface_distance.h"

namespace ealio::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(MapEval, StatisticsOfKnownDistances) {
  // 0.00, 0.01, ..., 0.99: mean 0.495, median 0.495, p95 0.9405 (numpy's linear quantile).
  std::vector<double> d;
  for (int i = 0; i < 100; ++i) d.push_back(0.01 * i);
  const MapDistanceStats s = ComputeMapStats(d, MapEvalParams());
  EXPECT_EQ(s.count, 100u);
  EXPECT_NEAR(s.mean, 0.495, 1e-12);
  EXPECT_NEAR(s.median, 0.495, 1e-12);
  EXPECT_NEAR(s.p95, 0.9405, 1e-12);
  EXPECT_NEAR(s.max, 0.99, 1e-12);
  EXPECT_NEAR(s.beyond_near, 0.89, 1e-12);  // 0.11 .. 0.99 (0.10 is not beyond)
  EXPECT_NEAR(s.beyond_far, 0.69, 1e-12);
  EXPECT_THROW(ComputeMapStats({}, MapEvalParams()), EvalError);
  EXPECT_THROW(ComputeMapStats({0.1, kNaN}, MapEvalParams()), EvalError);
  EXPECT_THROW(ComputeMapStats({0.1, -0.2}, MapEvalParams()), EvalError);
  MapEvalParams bad;
  bad.bin_seconds = 0.0;
  EXPECT_THROW(ComputeMapStats({0.1}, bad), EvalError);
}

TEST(MapEval, BinsByInsertionTimeWithTheirScans) {
  const std::vector<double> d = {0.0, 0.5, 0.02, 0.01, 0.4};
  const std::vector<double> t = {10.0, 10.2, 11.1, kNaN, 12.9};
  const std::vector<ScanFlags> scans = {
      {10.0, 0.8, false, true}, {10.2, 0.4, true, false}, {11.1, kNaN, false, true}};
  const MapEvalResult r = EvaluateMap(d, t, MapEvalParams(), scans);
  EXPECT_EQ(r.overall.count, 5u);
  EXPECT_EQ(r.untimed, 1u);
  ASSERT_EQ(r.bins.size(), 3u);  // [10, 11), [11, 12), [12, 13): the empty ones left out
  EXPECT_DOUBLE_EQ(r.bins[0].t_begin, 10.0);
  EXPECT_EQ(r.bins[0].stats.count, 2u);
  EXPECT_DOUBLE_EQ(r.bins[0].stats.beyond_far, 0.5);
  ASSERT_EQ(r.bins[0].scans.size(), 2u);
  EXPECT_TRUE(r.bins[0].scans[1].gated);
  EXPECT_DOUBLE_EQ(r.bins[1].stats.beyond_near, 0.0);
  EXPECT_DOUBLE_EQ(r.bins[2].t_begin, 12.0);
  EXPECT_TRUE(r.bins[2].scans.empty());
  EXPECT_THROW(EvaluateMap(d, {1.0}, MapEvalParams()), EvalError);
  EXPECT_NE(FormatMapTable(r).find("beyond 0.3000 m"), std::string::npos) << FormatMapTable(r);
}

TEST(MapEval, ReadsScanFlagsAndNamesTheBadLine) {
  const std::string path = ::testing::TempDir() + "/map_eval_scans.csv";
  std::ofstream(path) << "time,inserted,s_deg,gated,x\n1.5,1,0.75,0,a\n1.6,0,,1,b\n";
  const std::vector<ScanFlags> s = ReadScanFlags(path);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].s_deg, 0.75);
  EXPECT_TRUE(s[0].inserted);
  EXPECT_TRUE(std::isnan(s[1].s_deg));
  EXPECT_TRUE(s[1].gated);
  std::ofstream(path) << "time,inserted,s_deg,gated\n1.5,1,0.75,0\n1.6,0,oops,1\n";
  try {
    ReadScanFlags(path);
    FAIL();
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("map_eval_scans.csv:3"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "time,gated\n";
  EXPECT_THROW(ReadScanFlags(path), io::IoError);
  EXPECT_THROW(ReadScanFlags(path + ".missing"), io::IoError);
}

// Ten noise-free Avia frames of the demo scene put into the world at their true poses (each
// point at the pose of its own time, as undistortion would) make a map on the true surfaces.
// Shifting the last five by 0.3 m, as a registration error would, makes their points ghosts,
// in the insertion-time bin of those scans only.
class MapFromTruePoses : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string config = std::string(EALIO_SOURCE_DIR) + "/config";
    scene_ = new sim::SceneSpec(sim::LoadSceneFile(sim::ResolveSceneFile("demo", config)));
  }
  static void TearDownTestSuite() { delete scene_; }

  // Points and their insertion times (the scan's end); frames >= shift_from get `shift`.
  void Simulate(int shift_from, const Eigen::Vector3d& shift) {
    const sim::Trajectory trajectory(scene_->trajectories.begin()->second, scene_->terrain, 3);
    const sim::LidarMount mount = sim::MakeRig("avia").lidars[0];
    sim::LidarModelParams model = mount.model;
    model.range_sigma = 0.0;
    sim::LidarSimulator lidar(model, mount.T_body_lidar, 7);
    for (int k = 40; k < 50; ++k) {
      const LidarScan scan = lidar.Scan(*scene_->scene, trajectory, k);
      const Eigen::Vector3d offset = k >= shift_from ? shift : Eigen::Vector3d::Zero();
      for (const LidarPoint& p : scan.points) {
        const Eigen::Isometry3d T = trajectory.Pose(p.time) * mount.T_body_lidar;
        points_.push_back(T * p.p_lidar.cast<double>() + offset);
        times_.push_back(scan.time_end);
      }
    }
  }
  MapEvalResult Evaluate() const {
    const sim::SurfaceDistance surfaces(*scene_->scene);
    MapEvalParams params;
    params.bin_seconds = 0.5;
    return EvaluateMap(
        MapDistances(points_, [&](const Eigen::Vector3d& p) { return surfaces.Distance(p); }),
        times_, params);
  }

  static sim::SceneSpec* scene_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> times_;
};
sim::SceneSpec* MapFromTruePoses::scene_ = nullptr;

TEST_F(MapFromTruePoses, HasNoGhosts) {
  Simulate(1000, Eigen::Vector3d::Zero());
  const MapEvalResult r = Evaluate();
  ASSERT_GT(r.overall.count, 50000u);
  EXPECT_LT(r.overall.mean, 1e-3);
  EXPECT_LT(r.overall.p95, 1e-3);
  EXPECT_LT(r.overall.beyond_near, 1e-3);
  EXPECT_EQ(r.bins.size(), 2u);
}

TEST_F(MapFromTruePoses, AShiftedPoseShowsGhostsInItsBin) {
  Simulate(45, Eigen::Vector3d(0.2, 0.1, 0.2));  // 0.3 m
  const MapEvalResult r = Evaluate();
  ASSERT_EQ(r.bins.size(), 2u);
  EXPECT_LT(r.bins[0].stats.beyond_near, 1e-3);  // frames 40-44: true poses
  EXPECT_GT(r.bins[1].stats.beyond_near, 0.5);   // frames 45-49: shifted
  EXPECT_GT(r.bins[1].stats.mean, 0.15);
  EXPECT_GT(r.overall.beyond_near, 0.25);
}

}  // namespace
}  // namespace ealio::eval
