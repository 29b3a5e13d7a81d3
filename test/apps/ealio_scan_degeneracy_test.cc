// ealio_scan_degeneracy as a user runs it: a folder of scans with their poses, and bad input.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/pcd.h"
#include "io/trajectory.h"
#include "test/common/files.h"
#include "test/common/run_command.h"
#include "test/mapping/scenes.h"

namespace ealio {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;

const std::string kTool = std::string(EALIO_BINARY_DIR) + "/apps/ealio_scan_degeneracy";
const std::string kConfig = std::string(EALIO_SOURCE_DIR) + "/config/sim_avia.yaml";

std::string TempDir(const std::string& name) {
  return testing::FreshTempDir("ealio_scan_degeneracy_", name);
}

std::string ReadAll(const std::string& path) { return testing::ReadWholeFile(path); }

// Five scans of a box room, 0.17 m apart, in <dir>/clouds, and their poses in <dir>/poses.tum.
void WriteRoomSequence(const std::string& dir, int scans = 5) {
  const auto room = mapping::test::RoomPoints(Eigen::Vector3d(8, 6, 3), 200.0, 4);
  fs::create_directories(dir + "/clouds");
  std::vector<StampedPose> poses;
  for (int i = 0; i < scans; ++i) {
    StampedPose pose;
    pose.time = 100.0 + 0.5 * i;
    pose.p = Eigen::Vector3d(3.6 + 0.17 * i, 3.2 - 0.11 * i, 1.5);
    pose.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitZ()));
    std::vector<io::PcdPoint> cloud;
    for (const Eigen::Vector3d& p : room) {
      io::PcdPoint q;
      q.p = (pose.q.inverse() * (p - pose.p)).cast<float>();
      cloud.push_back(q);
    }
    io::WritePcd(dir + "/clouds/scan_" + std::to_string(i) + ".pcd", cloud);
    poses.push_back(pose);
  }
  io::WriteTum(dir + "/poses.tum", poses);
}

CommandResult Score(const std::string& dir, const std::string& extra = "") {
  return testing::RunCommand(kTool + " --clouds " + dir + "/clouds --poses " + dir +
                             "/poses.tum --config " + kConfig + " --out " + dir + "/out " + extra);
}

std::vector<std::string> Rows(const std::string& text) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return rows;
}

std::string Field(const std::string& row, int k) {
  std::istringstream in(row);
  std::string field;
  for (int i = 0; i <= k; ++i) std::getline(in, field, ',');
  return field;
}

int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(EalioScanDegeneracy, ScoresEveryScanAfterTheFirst) {
  const std::string dir = TempDir("room");
  WriteRoomSequence(dir);
  const CommandResult r = Score(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = ReadAll(dir + "/out/scan_degeneracy.csv");
  EXPECT_EQ(Lines(csv), 6) << csv;  // the header and a row per scan
  EXPECT_EQ(
      csv.rfind("index,time,points_downsampled,point_to_plane,angle,gicp,assessed,kappa_r", 0), 0u);
  const std::string json = ReadAll(dir + "/out/summary.json");
  EXPECT_NE(json.find("\"scans\": 5"), std::string::npos) << json;
  // The first scan has no map to match; the last one has, and is scored.
  const std::vector<std::string> rows = Rows(csv);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(Field(rows[1], 6), "0") << rows[1];
  EXPECT_EQ(Field(rows[5], 0), "4") << rows[5];
  EXPECT_EQ(Field(rows[5], 6), "1") << rows[5];
  EXPECT_GT(std::stod(Field(rows[5], 13)), 0.8) << rows[5];  // s_deg
  EXPECT_NE(json.find("\"assessed\": 3"), std::string::npos) << json;
  EXPECT_NE(json.find("\"gated\": 0"), std::string::npos) << json;  // a room is not degenerate
  EXPECT_NE(r.output.find("\"s_deg\": {\"p5\""), std::string::npos) << r.output;
  // Same input, same output.
  ASSERT_EQ(Score(dir).exit_code, 0);
  EXPECT_EQ(ReadAll(dir + "/out/scan_degeneracy.csv"), csv);
  // A forward field of view keeps fewer points.
  const CommandResult narrow = Score(dir, "--fov_deg 70.4");
  ASSERT_EQ(narrow.exit_code, 0) << narrow.output;
  EXPECT_NE(narrow.output.find("\"fov_deg\": 70.4"), std::string::npos) << narrow.output;
  fs::remove_all(dir);
}

// The same scans as ASCII PLY files (nine digits: every float exactly) score as the PCDs do.
TEST(EalioScanDegeneracy, PlyScansScoreAsThePcdOnes) {
  const std::string dir = TempDir("ply");
  WriteRoomSequence(dir);
  ASSERT_EQ(Score(dir).exit_code, 0);
  const std::string from_pcd = ReadAll(dir + "/out/scan_degeneracy.csv");
  for (int i = 0; i < 5; ++i) {
    const std::string pcd = dir + "/clouds/scan_" + std::to_string(i) + ".pcd";
    const std::vector<io::PcdPoint> cloud = io::ReadPcd(pcd);
    std::ofstream ply(dir + "/clouds/scan_" + std::to_string(i) + ".PLY");
    ply << "ply\nformat ascii 1.0\nelement vertex " << cloud.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    ply << std::setprecision(9);
    for (const io::PcdPoint& q : cloud) ply << q.p.x() << " " << q.p.y() << " " << q.p.z() << "\n";
    ply.close();
    fs::remove(pcd);
  }
  const CommandResult r = Score(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadAll(dir + "/out/scan_degeneracy.csv"), from_pcd);
  fs::remove_all(dir);
}

// A block whose largest singular value is below degeneracy.epsilon has an infinite kappa,
// which JSON cannot hold: summary.json gives null (the other tools' convention), the CSV "inf".
TEST(EalioScanDegeneracy, AnInfiniteKappaIsNullInTheSummary) {
  const std::string dir = TempDir("unbounded");
  WriteRoomSequence(dir);
  std::string yaml = ReadAll(kConfig);
  const std::string key = "  epsilon: 1.0e-6";
  ASSERT_NE(yaml.find(key), std::string::npos);
  yaml.replace(yaml.find(key), key.size(), "  epsilon: 1.0e30");  // every block below it
  const std::string config = dir + "/eps.yaml";
  std::ofstream(config) << yaml;
  const CommandResult r =
      testing::RunCommand(kTool + " --clouds " + dir + "/clouds --poses " + dir +
                          "/poses.tum --config " + config + " --out " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string json = ReadAll(dir + "/out/summary.json");
  EXPECT_NE(json.find("\"kappa_t\": {\"p5\": null"), std::string::npos) << json;
  EXPECT_EQ(json.find("inf"), std::string::npos) << json;
  EXPECT_NE(ReadAll(dir + "/out/scan_degeneracy.csv").find(",inf,inf,"), std::string::npos);
  fs::remove_all(dir);
}

// Bad input: one line naming the cause, exit 1 (input) or 2 (arguments), nothing half-written.
TEST(EalioScanDegeneracy, BadInputGivesOneClearMessage) {
  const std::string dir = TempDir("bad");
  WriteRoomSequence(dir, 3);
  CommandResult r = testing::RunCommand(kTool + " --clouds " + dir + "/clouds");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("are required"), std::string::npos) << r.output;
  EXPECT_EQ(Score(dir, "--fov_deg 0").exit_code, 2);
  r = Score(dir, "--mode fastest");
  EXPECT_EQ(r.exit_code, 2) << r.output;

  // More poses than clouds.
  std::ofstream(dir + "/poses.tum", std::ios::app) << "200 0 0 0 0 0 0 1\n";
  r = Score(dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("holds 4 poses for 3 clouds"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/out/scan_degeneracy.csv"));

  // A truncated cloud.
  WriteRoomSequence(dir, 3);
  const std::string pcd = dir + "/clouds/scan_1.pcd";
  fs::resize_file(pcd, fs::file_size(pcd) / 2);
  r = Score(dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("scan_1.pcd"), std::string::npos) << r.output;
  EXPECT_EQ(Lines(r.output), 1) << r.output;

  // No clouds at all.
  fs::remove_all(dir + "/clouds");
  fs::create_directories(dir + "/clouds");
  r = Score(dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("holds no .pcd or .ply file"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ealio
