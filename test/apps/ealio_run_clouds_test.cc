// ealio_run on folders of point clouds (io/cloud_folder.h): the LiDAR-only mode end to end, on
// the simulated demo written out as PCD files and on the real sequence of realdata/
// balm_realworld (60 scans of a 64-beam spinning LiDAR, 2 Hz, with the poses of a LiDAR-inertial
// odometry). The real data sits beside the repository (../shared/realdata) or where
// EALIO_REALDATA says; without it those tests are skipped.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../lio/sim_fixture.h"
#include "eval/evaluate.h"
#include "io/bag_reader.h"
#include "io/pcd.h"
#include "io/trajectory.h"
#include "test/common/run_command.h"

namespace ealio {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;

CommandResult RunApp(const std::string& args) {
  return testing::RunCommand(std::string(EALIO_BINARY_DIR) + "/apps/ealio_run " + args +
                             " --progress=false");
}

std::string TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ealio_clouds_test_" + name + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir.string();
}

std::string RealSequenceDir() {
  const char* env = std::getenv("EALIO_REALDATA");
  const std::string root =
      env != nullptr ? std::string(env) : std::string(EALIO_SOURCE_DIR) + "/../shared/realdata";
  return root + "/balm_realworld";
}

double ApeRmse(const std::string& est, const std::vector<StampedPose>& ref) {
  eval::EvalParams params;  // SE(3) alignment
  params.compute_rpe = false;
  return eval::Evaluate(io::ReadTum(est), ref, params).ape.trans.rmse;
}

// The demo's scans as a cloud folder: one PCD each, its points' times after the scan's first.
std::string DemoAsCloudFolder() {
  const std::string dir = TempDir("demo_clouds");
  fs::create_directories(dir);
  const lio::Config config = lio::testing::SimConfig();
  io::BagReaderParams in = config.input;
  in.imu_topic.clear();
  in.gt_topic.clear();
  io::BagReader reader(lio::testing::ShortDemoSequence().output.bag, in);
  std::ofstream times(dir + "/times.txt");
  times << std::setprecision(17);
  io::BagMessage msg;
  for (int i = 0; reader.Next(&msg); ++i) {
    EXPECT_EQ(msg.kind, io::BagMessageKind::kLidar);
    std::vector<io::PcdPoint> points;
    for (const LidarPoint& p : msg.scan.points) {
      points.push_back({p.p_lidar, p.intensity, p.time - msg.scan.time_begin});
    }
    std::ostringstream name;
    name << dir << "/" << std::setw(4) << std::setfill('0') << i << ".pcd";
    io::WritePcd(name.str(), points, /*with_time=*/true);
    times << msg.scan.time_begin << "\n";
  }
  return dir;
}

// Without an IMU file the folder runs LiDAR-only and tracks the demo as the Odometry does.
TEST(EalioRunClouds, TracksTheSimulatedDemoWithoutAnImu) {
  const std::string clouds = DemoAsCloudFolder();
  const std::string out = TempDir("demo_run");
  const CommandResult r =
      RunApp("--clouds " + clouds + " --config " + std::string(EALIO_SOURCE_DIR) +
             "/config/sim_avia.yaml --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LT(ApeRmse(out + "/trajectory.tum", lio::testing::ShortDemoSequence().ground_truth), 0.10);
  std::ifstream summary(out + "/summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)), {});
  EXPECT_NE(text.find(clouds), std::string::npos);  // the input is named
  fs::remove_all(out);
  fs::remove_all(clouds);
}

// With the demo's IMU as a CSV file the folder runs the LiDAR-inertial odometry.
TEST(EalioRunClouds, TracksTheSimulatedDemoWithAnImuCsv) {
  const std::string clouds = DemoAsCloudFolder();
  const lio::Config config = lio::testing::SimConfig();
  io::BagReaderParams in = config.input;
  in.lidar_topic.clear();
  in.gt_topic.clear();
  in.imu_acc_scale = 1.0;  // the file keeps the sensor's unit (g), as the config says
  io::BagReader reader(lio::testing::ShortDemoSequence().output.bag, in);
  const std::string imu = clouds + "/imu.csv";
  std::ofstream csv(imu);
  csv << "# t wx wy wz ax ay az\n" << std::setprecision(17);
  io::BagMessage msg;
  while (reader.Next(&msg)) {
    EXPECT_EQ(msg.kind, io::BagMessageKind::kImu);
    const ImuSample& s = msg.imu;
    csv << s.time << "," << s.gyro.x() << "," << s.gyro.y() << "," << s.gyro.z() << "," << s.acc.x()
        << "," << s.acc.y() << "," << s.acc.z() << "\n";
  }
  csv.close();
  const std::string out = TempDir("demo_imu_run");
  const CommandResult r =
      RunApp("--clouds " + clouds + " --imu_csv " + imu + " --config " +
             std::string(EALIO_SOURCE_DIR) + "/config/sim_avia.yaml --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<StampedPose> poses = io::ReadTum(out + "/trajectory.tum");
  EXPECT_GE(poses.size(), 55u);  // from the end of the still start on, as from the bag
  EXPECT_LE(poses.size(), 62u);
  EXPECT_LT(ApeRmse(out + "/trajectory.tum", lio::testing::ShortDemoSequence().ground_truth), 0.05);
  fs::remove_all(out);
  fs::remove_all(clouds);
}

TEST(EalioRunClouds, BadInputIsOneClearError) {
  const std::string config = std::string(EALIO_SOURCE_DIR) + "/config/velodyne.yaml";
  const std::string out = TempDir("bad");
  CommandResult r = RunApp("--clouds /no/such/folder --config " + config + " --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("/no/such/folder: not a folder"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out + "/summary.json"));  // the run folder says what happened

  r = RunApp("--bag x.bag --imu_csv imu.csv --config " + config + " --out " + out + "2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--imu_csv goes with --clouds"), std::string::npos) << r.output;
  r = RunApp("--bag x.bag --clouds . --config " + config + " --out " + out + "3");
  EXPECT_EQ(r.exit_code, 2) << r.output;

  // A cloud that does not parse is skipped with a warning naming it; the run goes on.
  const std::string clouds = TempDir("one_bad");
  fs::create_directories(clouds);
  std::ofstream(clouds + "/1.000000.pcd") << "not a cloud\n";
  r = RunApp("--clouds " + clouds + " --config " + config + " --out " + out + "4");
  EXPECT_NE(r.output.find("1.000000.pcd"), std::string::npos) << r.output;
  EXPECT_EQ(r.exit_code, 3) << r.output;  // no scan estimated: a failed run
  for (const char* suffix : {"", "2", "3", "4"}) fs::remove_all(out + suffix);
  fs::remove_all(clouds);
}

// Real scans, the LiDAR alone, with the shipped spinning-LiDAR config: within 0.10 m APE RMSE
// (SE(3)-aligned) of the published poses in every mode, and every scan's degeneracy scores
// finite and in range.
class RealSequence : public ::testing::TestWithParam<std::string> {};

TEST_P(RealSequence, TracksThePublishedPosesLidarOnly) {
  const std::string dir = RealSequenceDir();
  if (!fs::exists(dir + "/poses.txt")) {
    GTEST_SKIP() << "no real sequence at " << dir << " (set EALIO_REALDATA to its parent)";
  }
  const std::string out = TempDir("real_" + GetParam());
  const CommandResult r =
      RunApp("--clouds " + dir + " --config " + std::string(EALIO_SOURCE_DIR) +
             "/config/velodyne.yaml --frame lidar --mode " + GetParam() + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<StampedPose> ref = io::ReadPoseFile(dir + "/poses.txt");
  const double rmse = ApeRmse(out + "/trajectory.tum", ref);
  std::cout << "real sequence, " << GetParam() << ": APE RMSE " << rmse << " m\n";
  EXPECT_LT(rmse, 0.10);

  std::ifstream csv(out + "/scans.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
  int scored = 0, rows = 0;
  for (std::string row; std::getline(csv, row); ++rows) {
    std::vector<std::string> cells;
    for (std::stringstream ss(row); std::getline(ss, line, ',');) cells.push_back(line);
    for (std::size_t c = 0; c < header.size() && c < cells.size(); ++c) {
      if (cells[c].empty()) continue;
      const double v = std::stod(cells[c]);
      if (header[c] == "kappa_r" || header[c] == "kappa_t") {
        EXPECT_GE(v, 1.0) << row;
      }
      if (header[c] == "s_deg") {
        ++scored;
        EXPECT_TRUE(v >= 0.0 && v <= 1.0) << row;
      }
    }
  }
  EXPECT_EQ(rows, 60);
  EXPECT_EQ(scored, 59);  // every scan but the first, which starts the map
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(AllModes, RealSequence, ::testing::Values("baseline", "angle", "full"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace ealio
