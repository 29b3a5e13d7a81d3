#include "lio/run_writer.h"

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/io_error.h"

namespace ealio::lio {
namespace {

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A restart shows in scans.csv (state and reset columns) and in summary.json (its events).
// Every column of scans.csv is described, with its unit, in docs/scans_csv.md.
TEST(RunWriter, EveryScansCsvColumnIsDocumented) {
  std::ifstream in(std::string(EALIO_SOURCE_DIR) + "/docs/scans_csv.md");
  ASSERT_TRUE(in) << "docs/scans_csv.md";
  std::stringstream doc;
  doc << in.rdbuf();
  std::stringstream header(RunWriter::CsvHeader());
  int columns = 0;
  for (std::string column; std::getline(header, column, ',');) {
    ++columns;
    EXPECT_NE(doc.str().find("`" + column + "`"), std::string::npos)
        << "scans.csv column '" << column << "' is not in docs/scans_csv.md";
  }
  EXPECT_GT(columns, 50);
}

TEST(RunWriter, RecordsRestartsAndTheState) {
  const std::string dir =
      std::string(EALIO_BINARY_DIR) + "/test_data/run_writer_" + std::to_string(::getpid());
  {
    RunWriter writer(dir, RunInfo{"b.bag", "c.yaml", "full", "imu", 1, {}, ""},
                     Eigen::Isometry3d::Identity());
    Estimate a;
    a.time = 10.0;
    a.state.v_world = Eigen::Vector3d(1.5, -0.25, 0.0);
    writer.Add(a);
    Estimate b;
    b.time = 10.1;
    b.reset = DivergenceReason::kImuGap;
    b.still = true;
    b.weak_directions = 2;
    b.correction = 0.0123;
    b.noise_share = 1.25;
    b.gravity_world = Eigen::Vector3d(0.0, std::sin(0.01), -std::cos(0.01)) * 9.8;
    writer.Add(b);
    writer.WriteSummary("completed");
  }
  const std::vector<std::string> lines = Lines(dir + "/scans.csv");
  ASSERT_EQ(lines.size(), 3u);
  const std::vector<std::string> header = Fields(lines[0]);
  ASSERT_EQ(header.back(), "noise_share");
  for (int row : {1, 2}) EXPECT_EQ(Fields(lines[row]).size(), header.size()) << lines[row];
  const auto column = [&](const std::string& name) {
    return std::find(header.begin(), header.end(), name) - header.begin();
  };
  EXPECT_EQ(Fields(lines[1])[column("reset")], "");
  EXPECT_EQ(Fields(lines[2])[column("reset")], "imu_gap");
  EXPECT_EQ(Fields(lines[1])[column("still")], "0");
  EXPECT_EQ(Fields(lines[2])[column("still")], "1");
  EXPECT_EQ(Fields(lines[2])[column("weak_directions")], "2");
  EXPECT_NEAR(std::stod(Fields(lines[2])[column("gravity_tilt_deg")]), 0.5730, 1e-4);
  EXPECT_EQ(std::stod(Fields(lines[1])[column("gravity_tilt_deg")]), 0.0);  // no gravity yet
  EXPECT_EQ(std::stod(Fields(lines[1])[column("vx")]), 1.5);
  EXPECT_EQ(Fields(lines[2])[column("correction_m")], "0.012300");
  EXPECT_EQ(Fields(lines[1])[column("correction_m")], "0.000000");
  EXPECT_EQ(Fields(lines[2])[column("noise_share")], "1.2500");
  EXPECT_EQ(Fields(lines[1])[column("noise_share")], "");  // unknown
  const std::string summary = ReadFile(dir + "/summary.json");
  EXPECT_NE(summary.find("\"resets\": 1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"reason\": \"imu_gap\""), std::string::npos) << summary;
  std::filesystem::remove_all(dir);
}

std::string FreshDir(const std::string& name) {
  const std::string dir =
      std::string(EALIO_BINARY_DIR) + "/test_run_writer_" + name + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  return dir;
}

const RunInfo kInfo{"b.bag", "c.yaml", "full", "imu", 1, {}, ""};

// Two runs into one folder would interleave their lines: the second is refused before it
// touches a file, and the folder is free again once the first is done.
TEST(RunWriter, ASecondWriterIntoTheSameFolderIsRefused) {
  const std::string dir = FreshDir("lock");
  {
    RunWriter first(dir, kInfo, Eigen::Isometry3d::Identity());
    const std::string summary = ReadFile(dir + "/summary.json");
    EXPECT_THROW(RunWriter(dir, kInfo, Eigen::Isometry3d::Identity()), RunFolderBusy);
    EXPECT_EQ(ReadFile(dir + "/summary.json"), summary);
  }
  EXPECT_NO_THROW(RunWriter(dir, kInfo, Eigen::Isometry3d::Identity()));
  std::filesystem::remove_all(dir);
}

// The outputs of an earlier run (its map, its evaluation, its odometry bag) do not survive
// into a new run's folder; files that are not a run's are left alone.
TEST(RunWriter, StaleOutputsAreRemovedAtStart) {
  const std::string dir = FreshDir("stale");
  std::filesystem::create_directories(dir);
  for (const char* name : {"map.pcd", "ape.json", "odometry.bag", "map.pcd.tmp", "notes.txt"})
    std::ofstream(dir + "/" + name) << "old";
  RunWriter writer(dir, kInfo, Eigen::Isometry3d::Identity());
  for (const char* name : {"map.pcd", "ape.json", "odometry.bag", "map.pcd.tmp"})
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + name)) << name;
  EXPECT_TRUE(std::filesystem::exists(dir + "/notes.txt"));
  std::filesystem::remove_all(dir);
}

// A write that fails at the close (a full disk: here a file-size limit) leaves the previous
// summary.json whole and no temporary behind, and says so; the same for map.pcd.
TEST(RunWriter, AFailedWriteKeepsThePreviousFileAndNoTemporary) {
  const std::string dir = FreshDir("full");
  RunWriter writer(dir, kInfo, Eigen::Isometry3d::Identity());
  const std::string before = ReadFile(dir + "/summary.json");
  ASSERT_GT(before.size(), 100u);
  mapping::VoxelMapParams params;
  mapping::VoxelMap map(params);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 20000; ++i) points.emplace_back(0.1 * (i % 200), 0.1 * (i / 200), 1.0);
  map.Insert(points);

  struct rlimit old_limit = {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  auto* old_handler = ::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails, no signal
  struct rlimit small = old_limit;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool summary_threw = false, map_threw = false;
  try {
    writer.WriteSummary("completed", {std::string(20000, 'x')});
  } catch (const io::IoError&) {
    summary_threw = true;
  }
  try {
    writer.WriteMap(map);
  } catch (const std::exception&) {
    map_threw = true;
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  ::signal(SIGXFSZ, old_handler);

  EXPECT_TRUE(summary_threw);
  EXPECT_EQ(ReadFile(dir + "/summary.json"), before);
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json.tmp"));
  EXPECT_TRUE(map_threw);
  EXPECT_FALSE(std::filesystem::exists(dir + "/map.pcd.tmp"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/map.pcd"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ealio::lio
