// ealio_run as a user runs it: exit codes, messages and the run folder.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../lio/sim_fixture.h"
#include "io/trajectory.h"
#include "test/common/run_command.h"

namespace ealio {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;

CommandResult RunApp(const std::string& args) {
  return testing::RunCommand(std::string(EALIO_BINARY_DIR) + "/apps/ealio_run " + args);
}

std::string Config() { return std::string(EALIO_SOURCE_DIR) + "/config/sim_avia.yaml"; }

std::string TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ealio_run_test_" + name + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir.string();
}

int CountLines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(EalioRun, WritesTheRunFolder) {
  const std::string out = TempDir("ok");
  const auto& seq = lio::testing::ShortDemoSequence();
  const CommandResult r = RunApp("--bag " + seq.output.bag + " --config " + Config() + " --out " +
                                 out + " --progress=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto poses = io::ReadTum(out + "/trajectory.tum");
  EXPECT_GE(poses.size(), 55u);
  EXPECT_EQ(CountLines(out + "/scans.csv"), static_cast<int>(poses.size()) + 1);  // + header
  EXPECT_TRUE(fs::file_size(out + "/map.pcd") > 1000);
  std::ifstream summary(out + "/summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)), {});
  EXPECT_NE(text.find("\"status\": \"completed\""), std::string::npos);
  EXPECT_NE(text.find("\"scans\": " + std::to_string(poses.size())), std::string::npos);
  fs::remove_all(out);
}

TEST(EalioRun, MissingBagIsAClearError) {
  const std::string out = TempDir("missing");
  const CommandResult r = RunApp("--bag /nonexistent.bag --config " + Config() + " --out " + out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent.bag"), std::string::npos) << r.output;
  // What was set up is kept and says why the run stopped.
  std::ifstream summary(out + "/summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)), {});
  EXPECT_NE(text.find("error"), std::string::npos);
  fs::remove_all(out);
}

TEST(EalioRun, ConfigErrorsNameTheKey) {
  const std::string out = TempDir("cfg");
  fs::create_directories(out);
  const std::string cfg = out + "/bad.yaml";
  std::ofstream(cfg) << "estimator:\n  windowsize: 2\n";
  const CommandResult r = RunApp("--bag x.bag --config " + cfg + " --out " + out + "/run");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("estimator.windowsize"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad.yaml"), std::string::npos) << r.output;
  const CommandResult missing =
      RunApp("--bag x.bag --config /nonexistent.yaml --out " + out + "/run");
  EXPECT_EQ(missing.exit_code, 2);
  const CommandResult mode =
      RunApp("--bag x.bag --config " + Config() + " --mode fastest --out " + out);
  EXPECT_EQ(mode.exit_code, 2);
  EXPECT_NE(mode.output.find("fastest"), std::string::npos) << mode.output;
  const CommandResult none = RunApp("");
  EXPECT_EQ(none.exit_code, 2);
  fs::remove_all(out);
}

}  // namespace
}  // namespace ealio
