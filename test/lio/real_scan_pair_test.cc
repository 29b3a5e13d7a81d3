// Real data: the scan pair of realdata/scan_pair (two scans of a spinning LiDAR outdoors, about
// 69k points each, with the relative pose small_gicp publishes), registered from the identity
// by ealio's preparation, voxel map and factors, the LiDAR alone. The data sits beside the
// repository (../shared/realdata) or where EALIO_REALDATA says; without it the test is skipped.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/so3.h"
#include "io/ply.h"
#include "lio/config.h"
#include "lio/scan_preparation.h"
#include "lio/sliding_window.h"
#include "mapping/voxel_map.h"

namespace ealio::lio {
namespace {

std::string ScanPairDir() {
  const char* env = std::getenv("EALIO_REALDATA");
  const std::string root =
      env != nullptr ? std::string(env) : std::string(EALIO_SOURCE_DIR) + "/../shared/realdata";
  return root + "/scan_pair";
}

std::vector<Eigen::Vector3d> Points(const std::string& path) {
  std::vector<Eigen::Vector3d> out;
  for (const io::PcdPoint& p : io::ReadPly(path)) out.push_back(p.p.cast<double>());
  return out;
}

Eigen::Isometry3d ReadMatrix4(const std::string& path) {
  std::ifstream in(path);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) in >> m(r, c);
  }
  EXPECT_TRUE(static_cast<bool>(in)) << path;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = m.topLeftCorner<3, 3>();
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

class RealScanPair : public ::testing::TestWithParam<Mode> {};

// Within 3 cm and 0.2 deg of the published pose (fast_gicp's differs from it by 1.9 cm and
// 0.23 deg), in every mode, with the shipped spinning-LiDAR config.
TEST_P(RealScanPair, RegistersToThePublishedPoseFromTheIdentity) {
  const std::string dir = ScanPairDir();
  if (!std::filesystem::exists(dir + "/source.ply")) {
    GTEST_SKIP() << "no real scan pair at " << dir << " (set EALIO_REALDATA to its folder)";
  }
  Config config = LoadConfig(std::string(EALIO_SOURCE_DIR) + "/config/velodyne.yaml");
  ApplyMode(GetParam(), &config.odometry);
  const bool normals = GetParam() != Mode::kBaseline;
  const ScanPreparation prep(config.odometry.preprocess, config.odometry.normals,
                             Eigen::Isometry3d::Identity());
  mapping::VoxelMap map(config.odometry.map);
  map.Insert(prep.Prepare(0.0, Points(dir + "/target.ply"), normals).map_points);
  const PreparedScan source = prep.Prepare(0.1, Points(dir + "/source.ply"), normals);

  const SlidingWindowEstimator estimator(config.odometry);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const SolveReport report = estimator.RegisterAt(source.body, map, 20, &T);
  ASSERT_TRUE(report.lidar_used);
  EXPECT_TRUE(report.solver_ok);

  const Eigen::Isometry3d ref = ReadMatrix4(dir + "/T_target_source.txt");
  const double dt = (T.translation() - ref.translation()).norm();
  const double dr_deg =
      so3::Log(Eigen::Matrix3d(ref.linear().transpose() * T.linear())).norm() * 180.0 / M_PI;
  RecordProperty("translation_error_m", std::to_string(dt));
  RecordProperty("rotation_error_deg", std::to_string(dr_deg));
  EXPECT_LT(dt, 0.03) << "translation " << T.translation().transpose() << ", published "
                      << ref.translation().transpose();
  EXPECT_LT(dr_deg, 0.2);
  EXPECT_GT(report.gicp + report.point_to_plane, 1000);
  const Eigen::Isometry3d other = ReadMatrix4(dir + "/T_target_source_fast_gicp.txt");
  RecordProperty("translation_error_fast_gicp_m",
                 std::to_string((T.translation() - other.translation()).norm()));
  RecordProperty(
      "rotation_error_fast_gicp_deg",
      std::to_string(so3::Log(Eigen::Matrix3d(other.linear().transpose() * T.linear())).norm() *
                     180.0 / M_PI));
}

INSTANTIATE_TEST_SUITE_P(AllModes, RealScanPair,
                         ::testing::Values(Mode::kBaseline, Mode::kAngle, Mode::kFull),
                         [](const auto& info) { return std::string(ToString(info.param)); });

}  // namespace
}  // namespace ealio::lio
