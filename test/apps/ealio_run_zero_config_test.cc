// ealio_run without a configuration: the simulated demo bag runs as with its shipped config,
// config_used.yaml repeats the run, and what the bag cannot tell is refused clearly.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../lio/sensor_bag.h"
#include "../lio/sim_fixture.h"
#include "eval/evaluate.h"
#include "io/bag_reader.h"
#include "io/bag_writer.h"
#include "io/trajectory.h"
#include "lio/config.h"
#include "test/common/run_command.h"

namespace ealio {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;

CommandResult RunTool(const std::string& app, const std::string& args) {
  return testing::RunCommand(std::string(EALIO_BINARY_DIR) + "/apps/" + app + " " + args);
}

std::string TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ealio_zero_config_" + name + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir.string();
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Four seconds of the short demo: without a config, with config/sim_avia.yaml, and with the
// first run's config_used.yaml (which holds the --duration); every trajectory byte for byte
// the same.
TEST(EalioRunZeroConfig, TheDemoRunsAsWithItsShippedConfigAndConfigUsedRepeatsIt) {
  const auto& seq = lio::testing::ShortDemoSequence();
  const std::string zero = TempDir("zero"), shipped = TempDir("shipped"), again = TempDir("again");
  const CommandResult r = RunTool(
      "ealio_run", "--bag " + seq.output.bag + " --out " + zero + " --progress=false --duration 4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("input.imu_acc_unit: g"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/tf_static, livox_imu -> livox_frame"), std::string::npos) << r.output;
  const CommandResult s = RunTool(
      "ealio_run", "--bag " + seq.output.bag + " --config " + EALIO_SOURCE_DIR +
                       "/config/sim_avia.yaml --out " + shipped + " --progress=false --duration 4");
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const CommandResult a =
      RunTool("ealio_run", "--bag " + seq.output.bag + " --config " + zero +
                               "/config_used.yaml --out " + again + " --progress=false");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const std::string trajectory = ReadText(zero + "/trajectory.tum");
  EXPECT_GT(trajectory.size(), 1000u);
  EXPECT_EQ(trajectory, ReadText(shipped + "/trajectory.tum"));
  EXPECT_EQ(trajectory, ReadText(again + "/trajectory.tum"));
  EXPECT_NE(ReadText(zero + "/summary.json").find("\"inferred\": [\"input.lidar_topic\""),
            std::string::npos);
  EXPECT_NE(ReadText(again + "/summary.json").find("\"inferred\": []"), std::string::npos);
  // The shipped config's run writes its complete configuration too.
  EXPECT_NO_THROW(lio::LoadConfig(shipped + "/config_used.yaml"));
  for (const std::string& dir : {zero, shipped, again}) fs::remove_all(dir);
}

TEST(EalioRunZeroConfig, FlagsAreWrittenIntoConfigUsed) {
  const auto& seq = lio::testing::ShortDemoSequence();
  const std::string out = TempDir("flags");
  const CommandResult r =
      RunTool("ealio_run", "--bag " + seq.output.bag + " --out " + out +
                               " --progress=false --duration 2.5 --mode baseline");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const lio::Config used = lio::LoadConfig(out + "/config_used.yaml");
  EXPECT_EQ(used.input.duration, 2.5);
  EXPECT_EQ(used.odometry.estimator.mode, lio::Mode::kBaseline);
  fs::remove_all(out);
}

// The demo without its IMU topics runs the LiDAR alone, says so, and tracks.
TEST(EalioRunZeroConfig, ABagWithoutAnImuRunsTheLidarAlone) {
  const auto& seq = lio::testing::ShortDemoSequence();
  const std::string bag = TempDir("no_imu") + ".bag", out = TempDir("no_imu_out");
  {
    io::BagReaderParams in;
    in.lidar_topic = "/livox/lidar";
    in.imu_topic.clear();
    io::BagReader reader(seq.output.bag, in);
    io::BagWriter writer(bag, io::BagCompression::kNone);
    io::BagMessage msg;
    while (reader.Next(&msg)) writer.WriteLivox("/livox/lidar", msg.scan, "livox_frame");
  }
  const CommandResult r =
      RunTool("ealio_run", "--bag " + bag + " --out " + out + " --progress=false");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("running the LiDAR alone"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("input.imu_topic: none"), std::string::npos) << r.output;
  eval::EvalParams params;
  params.compute_rpe = false;
  EXPECT_LT(
      eval::Evaluate(io::ReadTum(out + "/trajectory.tum"), seq.ground_truth, params).ape.trans.rmse,
      0.10);
  fs::remove(bag);
  fs::remove_all(out);
}

TEST(EalioRunZeroConfig, AMissingBagIsAnInputError) {
  const CommandResult r =
      RunTool("ealio_run", "--bag /nonexistent/x.bag --out " + TempDir("missing"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/x.bag"), std::string::npos) << r.output;
}

TEST(EalioBagInfo, SuggestsTheConfigEalioRunWouldInfer) {
  const auto& seq = lio::testing::ShortDemoSequence();
  const std::string file = TempDir("suggested") + ".yaml";
  const CommandResult r =
      testing::RunCommand("(" + std::string(EALIO_BINARY_DIR) + "/apps/ealio_bag_info --bag " +
                          seq.output.bag + " --suggest-config > " + file + ")");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("configuration read off the bag"), std::string::npos) << r.output;
  const lio::Config c = lio::LoadConfig(file);
  EXPECT_EQ(c.input.imu_topic, "/livox/imu");
  EXPECT_NE(ReadText(file).find("# inferred: "), std::string::npos);
  fs::remove(file);
}

}  // namespace
}  // namespace ealio
