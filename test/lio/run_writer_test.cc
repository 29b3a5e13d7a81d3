#include "lio/run_writer.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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
TEST(RunWriter, RecordsRestartsAndTheState) {
  const std::string dir =
      std::string(EALIO_BINARY_DIR) + "/test_data/run_writer_" + std::to_string(::getpid());
  {
    RunWriter writer(dir, RunInfo{"b.bag", "c.yaml", "full", "imu", 1},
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
    writer.Add(b);
    writer.WriteSummary("completed");
  }
  const std::vector<std::string> lines = Lines(dir + "/scans.csv");
  ASSERT_EQ(lines.size(), 3u);
  const std::vector<std::string> header = Fields(lines[0]);
  ASSERT_EQ(header.back(), "weak_directions");
  for (int row : {1, 2}) EXPECT_EQ(Fields(lines[row]).size(), header.size()) << lines[row];
  const auto column = [&](const std::string& name) {
    return std::find(header.begin(), header.end(), name) - header.begin();
  };
  EXPECT_EQ(Fields(lines[1])[column("reset")], "");
  EXPECT_EQ(Fields(lines[2])[column("reset")], "imu_gap");
  EXPECT_EQ(Fields(lines[1])[column("still")], "0");
  EXPECT_EQ(Fields(lines[2])[column("still")], "1");
  EXPECT_EQ(Fields(lines[2])[column("weak_directions")], "2");
  EXPECT_EQ(std::stod(Fields(lines[1])[column("vx")]), 1.5);
  const std::string summary = ReadFile(dir + "/summary.json");
  EXPECT_NE(summary.find("\"resets\": 1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"reason\": \"imu_gap\""), std::string::npos) << summary;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ealio::lio
