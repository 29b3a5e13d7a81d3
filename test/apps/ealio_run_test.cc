// ealio_run as a user runs it: exit codes, messages and the run folder.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../lio/sim_fixture.h"
#include "io/bag_reader.h"
#include "io/bag_writer.h"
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

// Into a log (stderr not a terminal, as here) the progress line is not drawn: no carriage
// returns, no blank lines, and a last line that says what the run did and where it went.
TEST(EalioRun, ALogGetsLinesNotAProgressLine) {
  const std::string out = TempDir("log");
  const auto& seq = lio::testing::ShortDemoSequence();
  const CommandResult r = RunApp("--bag " + seq.output.bag + " --config " + Config() + " --out " +
                                 out);  // --progress left at its default
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("\n\n"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.rfind("ealio_run: completed, ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find(" gated, "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" ms a scan (median) -> " + out + " (trajectory.tum"), std::string::npos)
      << r.output;
  fs::remove_all(out);
}

// On a terminal (a pseudo-terminal from util-linux's `script`) the progress line is drawn.
TEST(EalioRun, ATerminalGetsTheProgressLine) {
  if (testing::RunCommand("script --version").exit_code != 0) {
    GTEST_SKIP() << "util-linux's script is not installed";
  }
  const std::string out = TempDir("tty");
  const auto& seq = lio::testing::ShortDemoSequence();
  const std::string run = std::string(EALIO_BINARY_DIR) + "/apps/ealio_run --bag " +
                          seq.output.bag + " --config " + Config() + " --out " + out;
  const CommandResult r = testing::RunCommand("script -qec '" + run + "' /dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\r  scans "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ealio_run: completed, "), std::string::npos) << r.output;
  fs::remove_all(out);
}

// ealio_sim's progress bar follows the same rule: none in a log.
TEST(EalioSim, ALogGetsNoProgressBar) {
  const std::string out = TempDir("sim");
  const CommandResult r = testing::RunCommand(std::string(EALIO_BINARY_DIR) +
                                              "/apps/ealio_sim --scene demo --duration 0.5 "
                                              "--config_dir " +
                                              EALIO_SOURCE_DIR + "/config --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wrote "), std::string::npos) << r.output;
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

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// The short demo with `extra` arguments, into a fresh folder named `name`.
CommandResult RunShortDemo(const std::string& name, const std::string& extra,
                           std::string* out_dir = nullptr) {
  const std::string out = TempDir(name);
  if (out_dir) *out_dir = out;
  return RunApp("--bag " + lio::testing::ShortDemoSequence().output.bag + " --config " + Config() +
                " --out " + out + " --progress=false " + extra);
}

// --map_poses lays the map at a file's poses (here the ground truth) and summary.json says so.
TEST(EalioRun, MapPosesAreRecordedInTheSummary) {
  std::string out;
  const std::string truth = lio::testing::ShortDemoSequence().output.ground_truth;
  const CommandResult r = RunShortDemo("mapposes", "--map_poses " + truth, &out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(ReadText(out + "/summary.json").find("\"map_poses\": \"" + truth + "\""),
            std::string::npos);
  fs::remove_all(out);
}

// A map poses file that is missing, or that ends before the bag, is an error that says so; the
// second stops the run at the first scan without a pose and keeps what came before.
TEST(EalioRun, MapPosesThatDoNotCoverTheBagAreAnError) {
  std::string out;
  CommandResult r = RunShortDemo("mapposes_missing", "--map_poses /nonexistent.tum", &out);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent.tum"), std::string::npos) << r.output;
  fs::remove_all(out);

  const auto& truth = lio::testing::ShortDemoSequence().ground_truth;
  std::vector<StampedPose> first;
  for (const StampedPose& p : truth) {
    if (p.time < truth.front().time + 4.0) first.push_back(p);
  }
  const std::string dir = TempDir("mapposes_short_tum");
  fs::create_directories(dir);
  io::WriteTum(dir + "/first.tum", first);
  r = RunShortDemo("mapposes_short", "--map_poses " + dir + "/first.tum", &out);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the map poses hold no pose"), std::string::npos) << r.output;
  EXPECT_NE(ReadText(out + "/summary.json").find("\"status\": \"error"), std::string::npos);
  EXPECT_GE(io::ReadTum(out + "/trajectory.tum").size(), 10u);
  fs::remove_all(out);
  fs::remove_all(dir);
}

// A run that estimates nothing is not "completed": it exits 3 and says why the odometry
// never started (the still start skipped, too little data, a window past the end).
TEST(EalioRun, ARunWithoutScansFailsAndSaysWhy) {
  struct Case {
    const char* args;
    const char* reason;
  };
  for (const Case& c : {Case{"--start 4", "not still"}, Case{"--duration 0.05", "spans"},
                        Case{"--start 1000", "no IMU sample"}}) {
    std::string out;
    const CommandResult r = RunShortDemo("noscan", c.args, &out);
    EXPECT_EQ(r.exit_code, 3) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.reason), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_NE(ReadText(out + "/summary.json").find("\"status\": \"failed\""), std::string::npos)
        << c.args;
    fs::remove_all(out);
  }
}

// Window flags that are not a number of seconds, and a negative window, are usage errors,
// not silently the defaults.
TEST(EalioRun, BadWindowFlagsAreUsageErrors) {
  for (const char* args :
       {"--start nan", "--start inf", "--duration -1", "--duration nan", "--window_size -3",
        "--window_size 0", "--progress=sometimes", "--threads -1"}) {
    std::string out;
    const CommandResult r = RunShortDemo("badflag", args, &out);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    fs::remove_all(out);
  }
}

// --threads shares each scan among threads; the run folder's trajectory and map are the
// same bytes with one thread and with three.
TEST(EalioRun, ThreadCountChangesNoOutputByte) {
  std::string one, three;
  ASSERT_EQ(RunShortDemo("threads1", "--threads 1", &one).exit_code, 0);
  ASSERT_EQ(RunShortDemo("threads3", "--threads 3", &three).exit_code, 0);
  for (const char* file : {"/trajectory.tum", "/map.pcd"}) {
    std::ifstream a(one + file, std::ios::binary), b(three + file, std::ios::binary);
    const std::string bytes_a((std::istreambuf_iterator<char>(a)), {});
    const std::string bytes_b((std::istreambuf_iterator<char>(b)), {});
    EXPECT_FALSE(bytes_a.empty()) << file;
    EXPECT_EQ(bytes_a, bytes_b) << file;
  }
  fs::remove_all(one);
  fs::remove_all(three);
}

// A LiDAR whose every point is unusable (here: all inside the blind zone, as a LiDAR that
// reports every point at its origin) leaves an IMU-only trajectory: warned, and a degraded
// run (exit 3), never "completed".
TEST(EalioRun, AnUnusedLidarIsADegradedRun) {
  const std::string out = TempDir("blind");
  fs::create_directories(out);
  std::string yaml = ReadText(Config());
  const std::string key = "min_range: 1.0", blind = "min_range: 140.0";
  ASSERT_NE(yaml.find(key), std::string::npos);
  yaml.replace(yaml.find(key), key.size(), blind);
  std::ofstream(out + "/blind.yaml") << yaml;
  const CommandResult r =
      RunApp("--bag " + lio::testing::ShortDemoSequence().output.bag + " --config " + out +
             "/blind.yaml --out " + out + "/run --progress=false");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("without LiDAR registration"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the LiDAR constrained 0 of"), std::string::npos) << r.output;
  EXPECT_NE(ReadText(out + "/run/summary.json").find("\"status\": \"degraded\""),
            std::string::npos);
  fs::remove_all(out);
}

// Replace the first "key: value" line of `key` in `yaml` by "key: value".
void SetKey(std::string* yaml, const std::string& key, const std::string& value) {
  const size_t at = yaml->find(key + ":");
  ASSERT_NE(at, std::string::npos) << key;
  yaml->replace(at, yaml->find('\n', at) - at, key + ": " + value);
}

// What the bag reader finds (here: a PointCloud2 without per-point time, and a NaN point in
// each scan) is printed and counted in summary.json, not kept to itself.
TEST(EalioRun, ReaderWarningsArePrintedAndCounted) {
  const std::string out = TempDir("reader");
  fs::create_directories(out);
  {
    io::BagWriter bag(out + "/cloud.bag");
    for (int k = 0; k < 600; ++k) {
      ImuSample s;
      s.time = 100.0 + 0.005 * k;
      s.acc = Eigen::Vector3d(0, 0, 9.80665);
      bag.WriteImu("/livox/imu", s, "imu", 1.0 / 9.80665);
      if (k % 20 != 19) continue;
      LidarScan scan;
      scan.time_begin = scan.time_end = s.time;
      for (int i = 0; i < 400; ++i) {
        LidarPoint p;
        p.p_lidar = Eigen::Vector3f(5.0f + 0.01f * i, std::sin(0.1f * i), 1.0f);
        if (i == 7) p.p_lidar.x() = std::nanf("");  // dropped by the reader, and counted
        p.time = s.time;
        scan.points.push_back(p);
      }
      bag.WritePointCloud2("/points", scan, "lidar");
    }
  }
  std::string yaml = ReadText(Config());
  SetKey(&yaml, "lidar_topic", "/points");
  SetKey(&yaml, "lidar_format", "pointcloud2");
  SetKey(&yaml, "point_time", "none");
  std::ofstream(out + "/cloud.yaml") << yaml;
  const CommandResult r = RunApp("--bag " + out + "/cloud.bag --config " + out +
                                 "/cloud.yaml --out " + out + "/run --progress=false");
  EXPECT_NE(r.output.find("warning: topic /points: PointCloud2 without per-point time"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("warning: the bag reader dropped 30 non-finite points"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(ReadText(out + "/run/summary.json").find("\"warnings\": 0,"), std::string::npos);
  fs::remove_all(out);
}

// A recording paused for 100 s (every stamp after 4.5 s moved on, record times too): the
// restart extrapolates across it, so the run says so and is degraded, not "completed".
TEST(EalioRun, AnImuGapOfMinutesDegradesTheRun) {
  const std::string out = TempDir("pause");
  fs::create_directories(out);
  const lio::Config config = lio::LoadConfig(Config());
  {
    io::BagReader reader(lio::testing::ShortDemoSequence().output.bag, config.input);
    io::BagWriter bag(out + "/paused.bag");
    io::BagMessage msg;
    double t0 = -1.0;
    while (reader.Next(&msg)) {
      if (t0 < 0.0) t0 = msg.stamp;
      const double shift = msg.stamp - t0 > 4.5 ? 100.0 : 0.0;
      if (msg.kind == io::BagMessageKind::kImu) {
        msg.imu.time += shift;
        bag.WriteImu("/livox/imu", msg.imu, "imu", 1.0 / 9.80665);
      } else if (msg.kind == io::BagMessageKind::kLidar) {
        msg.scan.time_begin += shift;
        msg.scan.time_end += shift;
        for (LidarPoint& p : msg.scan.points) p.time += shift;
        bag.WriteLivox("/livox/lidar", msg.scan, "livox");
      }
    }
  }
  const CommandResult r = RunApp("--bag " + out + "/paused.bag --config " + Config() + " --out " +
                                 out + "/run --progress=false");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("not trustworthy"), std::string::npos) << r.output;
  // The terminal gives times into the bag, not epoch stamps (the files keep those).
  EXPECT_EQ(r.output.find("warning: t=1"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("the LiDAR constrained"), std::string::npos) << r.output;
  EXPECT_NE(ReadText(out + "/run/summary.json").find("\"status\": \"degraded\""),
            std::string::npos);
  fs::remove_all(out);
}

// input.gt_topic is for evaluation only: a bag without it runs all the same.
TEST(EalioRun, ABagWithoutTheGroundTruthTopicRuns) {
  const std::string out = TempDir("nogt");
  fs::create_directories(out);
  std::string yaml = ReadText(Config());
  SetKey(&yaml, "gt_topic", "/no_such_topic");
  std::ofstream(out + "/nogt.yaml") << yaml;
  const CommandResult r =
      RunApp("--bag " + lio::testing::ShortDemoSequence().output.bag + " --config " + out +
             "/nogt.yaml --out " + out + "/run --progress=false --duration 3");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  fs::remove_all(out);
}

// `ealio_run ... 2>&1 | head -c 300`: the closed pipe stops the run like SIGTERM, and the
// folder is finished (summary "interrupted" by SIGPIPE, a map), not left "running".
TEST(EalioRun, AClosedPipeStopsTheRunAndFinishesTheFolder) {
  const std::string out = TempDir("pipe");
  const CommandResult r =
      RunApp("--bag " + lio::testing::ShortDemoSequence().output.bag + " --config " + Config() +
             " --out " + out + " --progress=true 2>&1 | head -c 300 > /dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.output;  // head's
  const std::string summary = ReadText(out + "/summary.json");
  EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("SIGPIPE"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(out + "/map.pcd"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace ealio
