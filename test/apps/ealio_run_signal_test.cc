// ealio_run stopped by Ctrl-C (SIGINT) or SIGTERM in the middle of a run: it exits promptly
// with 128 + the signal's number and leaves a complete, consistent run folder.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "../lio/sim_fixture.h"
#include "io/bag_format.h"
#include "io/io_error.h"
#include "io/pcd.h"
#include "io/trajectory.h"
#include "test/common/run_command.h"

namespace ealio {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using testing::ChildProcess;

// ealio_run stops after the message in hand: within 1 s (0.05 s measured in Release). Under
// AddressSanitizer one scan takes about 0.5 s and the teardown another 0.4 s, so a sanitizer
// build is given more time for the same promise.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kExitSeconds = 5.0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr double kExitSeconds = 5.0;
#else
constexpr double kExitSeconds = 1.0;
#endif
#else
constexpr double kExitSeconds = 1.0;
#endif

// Long enough that the run is still going when the test signals it, even in a Release build.
const lio::testing::SimSequence& LongSequence() {
  static const lio::testing::SimSequence seq = [] {
    sim::SequenceSpec spec;
    spec.name = "signal_test";
    spec.scene = "demo";
    spec.duration = 20.0;
    spec.seed = 5;
    return lio::testing::CachedSequence(spec, "ealio_run_signal");
  }();
  return seq;
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Every line of a file that is written a line at a time ends with its newline.
bool EndsWithNewline(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  return !text.empty() && text.back() == '\n';
}

struct SignalCase {
  const char* name;
  int signal;
  int exit_code;  // 128 + signal, the shell's convention
  bool repeat;    // signal again and again while the run shuts down
};

std::string CaseName(const SignalCase& c) {
  return std::string(c.name) + (c.repeat ? "Twice" : "");
}

class EalioRunSignal : public ::testing::TestWithParam<SignalCase> {};

TEST_P(EalioRunSignal, StopsPromptlyAndKeepsAConsistentRunFolder) {
  const SignalCase& c = GetParam();
  const auto& seq = LongSequence();
  const fs::path out =
      fs::temp_directory_path() / ("ealio_run_signal_" + CaseName(c) + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string run_dir = (out / "run").string();
  ChildProcess run({std::string(EALIO_BINARY_DIR) + "/apps/ealio_run", "--bag", seq.output.bag,
                    "--config", std::string(EALIO_SOURCE_DIR) + "/config/sim_avia.yaml", "--out",
                    run_dir, "--progress=false"},
                   (out / "log.txt").string());
  ASSERT_TRUE(run.started());

  // Signal once the run is well under way: a few scans solved and written.
  const std::string trajectory = run_dir + "/trajectory.tum";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (ReadLines(trajectory).size() < 10 && run.Running() &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(10));
  }
  ASSERT_TRUE(run.Running()) << "the run ended before it could be signalled";
  const auto signalled = std::chrono::steady_clock::now();
  run.Signal(c.signal);
  while (c.repeat && run.Running() &&
         std::chrono::steady_clock::now() - signalled < milliseconds(10000)) {
    std::this_thread::sleep_for(milliseconds(5));
    run.Signal(c.signal);
  }
  ASSERT_TRUE(run.WaitFor(milliseconds(10000))) << "still running 10 s after the signal";
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  const std::string log = (out / "log.txt").string();
  std::ifstream log_in(log);
  const std::string log_text((std::istreambuf_iterator<char>(log_in)), {});
  EXPECT_LT(seconds, kExitSeconds) << log_text;
  EXPECT_EQ(run.exit_code(), c.exit_code) << log_text;

  // trajectory.tum and scans.csv: whole lines, one per scan, the same scans.
  const std::vector<StampedPose> poses = io::ReadTum(trajectory);
  ASSERT_GE(poses.size(), 10u);
  EXPECT_TRUE(EndsWithNewline(trajectory));
  const std::vector<std::string> rows = ReadLines(run_dir + "/scans.csv");
  ASSERT_EQ(rows.size(), poses.size() + 1);  // + the header
  EXPECT_TRUE(EndsWithNewline(run_dir + "/scans.csv"));
  const auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  for (size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(commas(rows[i]), commas(rows[0])) << "row " << i << ": " << rows[i];
    EXPECT_NEAR(std::stod(rows[i]), poses[i - 1].time, 1e-4) << "row " << i;
  }

  // summary.json: valid JSON (Python's parser), interrupted, the same scan count.
  const testing::CommandResult summary = testing::RunCommand(
      "/usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); "
      "print(s[\"status\"], s[\"scans\"], s[\"notes\"])' " +
      run_dir + "/summary.json");
  ASSERT_EQ(summary.exit_code, 0) << summary.output;
  EXPECT_EQ(summary.output.rfind("interrupted " + std::to_string(poses.size()) + " ", 0), 0u)
      << summary.output;
  EXPECT_NE(summary.output.find(c.name), std::string::npos) << summary.output;
  EXPECT_FALSE(fs::exists(run_dir + "/summary.json.tmp"));

  // map.pcd: the map as it was when the run stopped, readable.
  EXPECT_GT(io::ReadPcd(run_dir + "/map.pcd").size(), 1000u);
  EXPECT_FALSE(fs::exists(run_dir + "/map.pcd.tmp"));
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Signals, EalioRunSignal,
                         ::testing::Values(SignalCase{"SIGINT", SIGINT, 130, false},
                                           SignalCase{"SIGTERM", SIGTERM, 143, false},
                                           // The reader of a pipe on stderr went away.
                                           SignalCase{"SIGPIPE", SIGPIPE, 141, false},
                                           // Ctrl-C pressed again while the outputs are written.
                                           SignalCase{"SIGINT", SIGINT, 130, true}),
                         [](const ::testing::TestParamInfo<SignalCase>& info) {
                           return CaseName(info.param);
                         });

// SIGKILL gives no chance to close odometry.bag: its index is never written, and the
// estimates of every chunk closed before the kill are still read (in file order).
TEST(EalioRunFolder, OdometryBagKeepsItsEstimatesThroughSigkill) {
  const auto& seq = LongSequence();
  const fs::path out = fs::temp_directory_path() / ("ealio_run_kill" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string run_dir = (out / "run").string();
  ChildProcess run({std::string(EALIO_BINARY_DIR) + "/apps/ealio_run", "--bag", seq.output.bag,
                    "--config", std::string(EALIO_SOURCE_DIR) + "/config/sim_avia.yaml", "--out",
                    run_dir, "--progress=false", "--write_bag"},
                   (out / "log.txt").string());
  ASSERT_TRUE(run.started());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (ReadLines(run_dir + "/trajectory.tum").size() < 60 && run.Running() &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(10));
  }
  ASSERT_TRUE(run.Running());
  run.Signal(SIGKILL);
  ASSERT_TRUE(run.WaitFor(milliseconds(10000)));
  const size_t poses = ReadLines(run_dir + "/trajectory.tum").size();
  io::BagRecordScanner scanner(run_dir + "/odometry.bag");
  io::RawBagMessage msg;
  size_t read = 0;
  try {
    while (scanner.Next(&msg)) ++read;
  } catch (const io::IoError&) {  // the chunk open at the kill
  }
  std::cout << "odometry.bag after SIGKILL: " << read << " of " << poses << " estimates\n";
  EXPECT_GE(read + 40, poses);
  EXPECT_GT(read, 0u);
  fs::remove_all(out);
}

// A second run into a folder another run is writing is refused (exit 2) and leaves the
// first run's files alone.
TEST(EalioRunFolder, ASecondRunIntoABusyFolderIsRefused) {
  const auto& seq = LongSequence();
  const fs::path out = fs::temp_directory_path() / ("ealio_run_busy" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  const std::string run_dir = (out / "run").string();
  const std::string config = std::string(EALIO_SOURCE_DIR) + "/config/sim_avia.yaml";
  ChildProcess run({std::string(EALIO_BINARY_DIR) + "/apps/ealio_run", "--bag", seq.output.bag,
                    "--config", config, "--out", run_dir, "--progress=false"},
                   (out / "log.txt").string());
  ASSERT_TRUE(run.started());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (ReadLines(run_dir + "/trajectory.tum").size() < 3 && run.Running() &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(10));
  }
  ASSERT_TRUE(run.Running());
  const testing::CommandResult second = testing::RunCommand(
      std::string(EALIO_BINARY_DIR) + "/apps/ealio_run --bag " + seq.output.bag + " --config " +
      config + " --out " + run_dir + " --progress=false");
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(second.output.find("another ealio_run"), std::string::npos) << second.output;
  run.Signal(SIGTERM);
  ASSERT_TRUE(run.WaitFor(milliseconds(10000)));
  EXPECT_EQ(run.exit_code(), 143);
  const std::vector<std::string> rows = ReadLines(run_dir + "/scans.csv");
  EXPECT_EQ(rows.size(), io::ReadTum(run_dir + "/trajectory.tum").size() + 1);
  fs::remove_all(out);
}

}  // namespace
}  // namespace ealio
