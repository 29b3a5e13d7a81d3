// ealio_map_eval as a user runs it: a run's map against its sequence's scene, and bad input.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "../lio/sim_fixture.h"
#include "io/pcd.h"
#include "test/common/files.h"
#include "test/common/run_command.h"

namespace ealio {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;

const std::string kApps = std::string(EALIO_BINARY_DIR) + "/apps/";

std::string TempDir(const std::string& name) {
  return testing::FreshTempDir("ealio_map_eval_test_", name);
}

std::string ReadAll(const std::string& path) { return testing::ReadWholeFile(path); }

// The number after `"key": ` following the first `after` in `text`.
double NumberAfter(const std::string& text, const std::string& after, const std::string& key) {
  const size_t at = text.find(after);
  if (at == std::string::npos) return -1.0;
  const size_t k = text.find("\"" + key + "\": ", at);
  return k == std::string::npos ? -1.0 : std::stod(text.substr(k + key.size() + 4));
}

CommandResult MapEval(const std::string& args) {
  return testing::RunCommand(kApps + "ealio_map_eval " + args);
}

TEST(EalioMapEval, TheDemoRunsMapLiesOnTheTrueSurfaces) {
  const auto& seq = lio::testing::ShortDemoSequence();
  const std::string run = TempDir("run"), out = run + "/eval";
  const CommandResult r = testing::RunCommand(
      kApps + "ealio_run --bag " + seq.output.bag + " --config " + EALIO_SOURCE_DIR +
      "/config/sim_avia.yaml --out " + run + " --progress=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CommandResult e = MapEval("--map " + run + "/map.pcd --sequence " + seq.dir + " --scans " +
                                  run + "/scans.csv --out " + out);
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_NE(e.output.find("distance to the true surfaces"), std::string::npos) << e.output;
  const std::string json = ReadAll(out + "/map_eval.json");
  const double mean = NumberAfter(json, "\"overall\"", "mean");
  const double far = NumberAfter(json, "\"overall\"", "beyond_far");
  EXPECT_GE(mean, 0.0) << json.substr(0, 600);
  EXPECT_LT(mean, 0.05) << json.substr(0, 600);  // the demo tracks to a few centimetres
  EXPECT_GE(far, 0.0);
  EXPECT_LT(far, 0.02);
  EXPECT_EQ(json.find("\"untimed\": 0"), json.find("\"untimed\""));  // every point dated
  EXPECT_NE(json.find("\"s_deg\": "), std::string::npos);            // the bins' scans
  const auto points = io::ReadPcd(out + "/map_distance.pcd");
  EXPECT_EQ(points.size(), io::ReadPcd(run + "/map.pcd").size());
  // The plots, where /usr/bin/python3 has matplotlib.
  if (testing::RunCommand("/usr/bin/python3 -c 'import numpy, matplotlib'").exit_code == 0) {
    const CommandResult p =
        testing::RunCommand("/usr/bin/python3 " + std::string(EALIO_SOURCE_DIR) +
                            "/scripts/plot_map_eval.py --max_points 5000 " + out);
    EXPECT_EQ(p.exit_code, 0) << p.output;
    EXPECT_TRUE(fs::exists(out + "/map_distance_top.png"));
    EXPECT_TRUE(fs::exists(out + "/map_ghosts_time.png"));
  }
  fs::remove_all(run);
}

TEST(EalioMapEval, BadInputGivesOneMessageAndExitCodeOne) {
  const auto& seq = lio::testing::ShortDemoSequence();
  const std::string dir = TempDir("bad"), out = dir + "/out";
  auto expect_error = [&](const std::string& args, const std::string& names) {
    const CommandResult r = MapEval(args + " --out " + out);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(names), std::string::npos) << r.output;
  };
  expect_error("--map " + dir + "/missing.pcd --sequence " + seq.dir, "missing.pcd");
  io::WritePcd(dir + "/empty.pcd", std::vector<io::PcdPoint>{});
  expect_error("--map " + dir + "/empty.pcd --sequence " + seq.dir, "has no points");
  std::ofstream(dir + "/garbage.pcd") << "not a point cloud\n";
  expect_error("--map " + dir + "/garbage.pcd --sequence " + seq.dir, "garbage.pcd");
  io::WritePcd(dir + "/one.pcd", std::vector<io::PcdPoint>{io::PcdPoint{}}, true);
  expect_error("--map " + dir + "/one.pcd --sequence " + dir, "meta.yaml does not exist");
  fs::create_directories(dir + "/noscene");
  std::ofstream(dir + "/noscene/meta.yaml") << "name: x\nduration: 3\n";
  expect_error("--map " + dir + "/one.pcd --sequence " + dir + "/noscene", "names no scene");
  std::ofstream(dir + "/scans.csv") << "time,s_deg\n";
  expect_error("--map " + dir + "/one.pcd --sequence " + seq.dir + " --scans " + dir + "/scans.csv",
               "no column 'gated'");
  expect_error("--sequence " + seq.dir, "--map is required");
  EXPECT_FALSE(fs::exists(out + "/map_eval.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ealio
