// Runs the ealio_eval tool end to end, when it has been built next to the tests.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "io/bag_writer.h"
#include "io/trajectory.h"

namespace {

namespace fs = std::filesystem;

const std::string kApp = std::string(EALIO_BINARY_DIR) + "/apps/ealio_eval";
const std::string kData = std::string(EALIO_SOURCE_DIR) + "/test/data/eval/";

const std::string kDeadReckon = std::string(EALIO_BINARY_DIR) + "/apps/ealio_dead_reckon";

int RunApp(const std::string& args, const fs::path& log, const std::string& app = kApp) {
  const int status = std::system((app + " " + args + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class EvalApp : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kApp)) GTEST_SKIP() << kApp << " is not built";
    dir_ = fs::temp_directory_path() / ("ealio_eval_app_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path dir_;
};

TEST_F(EvalApp, WritesResultsForTheFixedPair) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunApp("--est " + kData + "est.tum --ref " + kData + "ref.tum --align none --delta 2 " +
                       "--out " + out.string() + " --table " + (dir_ / "t.csv").string() +
                       " --sequence seq --mode full",
                   dir_ / "log.txt"),
            0)
      << ReadAll(dir_ / "log.txt");
  EXPECT_NE(ReadAll(out / "ape.json").find("\"rmse\": 0.630872411824"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "ape_per_pose.csv"));
  EXPECT_EQ(ReadAll(dir_ / "t.csv"),
            "sequence,mode,rmse,mean,max\nseq,full,0.630872411824,0.42,1.3\n");
}

// Bad input exits 1, a bad or missing flag 2 (the rule of every tool, README "Exit codes").
TEST_F(EvalApp, BadInputGivesOneMessageAndItsExitCode) {
  const fs::path log = dir_ / "log.txt";
  EXPECT_EQ(RunApp("--est " + (dir_ / "missing.tum").string() + " --ref " + kData + "ref.tum", log),
            1);
  EXPECT_NE(ReadAll(log).find("missing.tum"), std::string::npos) << ReadAll(log);
  std::ofstream(dir_ / "bad.tum") << "0 1 2 3 0 0 0 1\n1 1 2\n";
  EXPECT_EQ(RunApp("--est " + (dir_ / "bad.tum").string() + " --ref " + kData + "ref.tum", log), 1);
  EXPECT_NE(ReadAll(log).find("bad.tum:2"), std::string::npos) << ReadAll(log);
  EXPECT_EQ(RunApp("--est " + kData + "est.tum --ref " + kData + "ref.tum --t_offset 50", log), 1);
  EXPECT_NE(ReadAll(log).find("no matching timestamps"), std::string::npos) << ReadAll(log);
  EXPECT_EQ(RunApp("--est " + kData + "est.tum --ref " + kData + "ref.tum --align affine", log), 2);
  EXPECT_EQ(RunApp("--est " + kData + "est.tum", log), 2);
  // An empty file or a directory is named, not "the estimate".
  std::ofstream(dir_ / "empty.tum").close();
  EXPECT_EQ(RunApp("--est " + (dir_ / "empty.tum").string() + " --ref " + kData + "ref.tum", log),
            1);
  EXPECT_NE(ReadAll(log).find("empty.tum"), std::string::npos) << ReadAll(log);
  EXPECT_EQ(RunApp("--est " + dir_.string() + " --ref " + kData + "ref.tum", log), 1);
  EXPECT_NE(ReadAll(log).find("is a directory"), std::string::npos) << ReadAll(log);
}

// An IMU standing still for 10 s with a bias, written in g as the Livox IMU writes it, and a
// reference standing still: told the bias by a static start, the bound stays put; told
// nothing, it drifts b t^2 / 2 along the one axis it is asked for.
TEST_F(EvalApp, DeadReckonWritesTheBoundOfAStillImu) {
  if (!fs::exists(kDeadReckon)) GTEST_SKIP() << kDeadReckon << " is not built";
  const Eigen::Vector3d bias(0.02, -0.01, 0.0);
  {
    ealio::io::BagWriter bag((dir_ / "still.bag").string());
    for (int k = 0; k <= 1000; ++k) {
      ealio::ImuSample s;
      s.time = 100.0 + 0.01 * k;
      s.acc = Eigen::Vector3d(0, 0, 9.80665) + bias;
      bag.WriteImu("/livox/imu", s, "livox_frame", 1.0 / 9.80665);
    }
  }
  std::vector<ealio::StampedPose> ref(11);
  for (int k = 0; k <= 10; ++k) ref[k].time = 100.0 + k;
  ealio::io::WriteTum((dir_ / "ref.tum").string(), ref);
  const std::string common = "--bag " + (dir_ / "still.bag").string() + " --ref " +
                             (dir_ / "ref.tum").string() + " --out " + (dir_ / "dr.tum").string();
  ASSERT_EQ(RunApp(common + " --static_bias_seconds 2", dir_ / "log.txt", kDeadReckon), 0)
      << ReadAll(dir_ / "log.txt");
  EXPECT_LT(ealio::io::ReadTum((dir_ / "dr.tum").string()).back().p.norm(), 1e-6);
  ASSERT_EQ(RunApp(common + " --axis 1,0,0", dir_ / "log.txt", kDeadReckon), 0)
      << ReadAll(dir_ / "log.txt");
  const Eigen::Vector3d end = ealio::io::ReadTum((dir_ / "dr.tum").string()).back().p;
  EXPECT_NEAR(end.x(), 0.5 * bias.x() * 100.0, 1e-4);  // written in g as float64
  EXPECT_EQ(end.y(), 0.0);
}

// One NaN sample in the bag costs that sample, with a warning, not every pose after it.
TEST_F(EvalApp, DeadReckonDropsANonFiniteSampleAndSaysSo) {
  if (!fs::exists(kDeadReckon)) GTEST_SKIP() << kDeadReckon << " is not built";
  {
    ealio::io::BagWriter bag((dir_ / "nan.bag").string());
    for (int k = 0; k <= 1000; ++k) {
      ealio::ImuSample s;
      s.time = 100.0 + 0.01 * k;
      s.acc = Eigen::Vector3d(0, 0, 9.80665);
      if (k == 300) s.acc.x() = std::nan("");
      bag.WriteImu("/livox/imu", s, "livox_frame", 1.0 / 9.80665);
    }
  }
  std::vector<ealio::StampedPose> ref(11);
  for (int k = 0; k <= 10; ++k) ref[k].time = 100.0 + k;
  ealio::io::WriteTum((dir_ / "ref.tum").string(), ref);
  ASSERT_EQ(RunApp("--bag " + (dir_ / "nan.bag").string() + " --ref " +
                       (dir_ / "ref.tum").string() + " --out " + (dir_ / "dr.tum").string(),
                   dir_ / "log.txt", kDeadReckon),
            0)
      << ReadAll(dir_ / "log.txt");
  EXPECT_NE(ReadAll(dir_ / "log.txt").find("1 non-finite IMU samples"), std::string::npos)
      << ReadAll(dir_ / "log.txt");
  for (const ealio::StampedPose& p : ealio::io::ReadTum((dir_ / "dr.tum").string())) {
    EXPECT_TRUE(p.p.allFinite()) << p.time;
  }
  // An empty reference is named.
  std::ofstream(dir_ / "empty.tum").close();
  EXPECT_EQ(RunApp("--bag " + (dir_ / "nan.bag").string() + " --ref " +
                       (dir_ / "empty.tum").string() + " --out " + (dir_ / "dr.tum").string(),
                   dir_ / "log.txt", kDeadReckon),
            1);
  EXPECT_NE(ReadAll(dir_ / "log.txt").find("empty.tum"), std::string::npos)
      << ReadAll(dir_ / "log.txt");
}

TEST_F(EvalApp, DeadReckonBadInputGivesOneMessageAndItsExitCode) {
  if (!fs::exists(kDeadReckon)) GTEST_SKIP() << kDeadReckon << " is not built";
  const fs::path log = dir_ / "log.txt";
  const std::string out = " --out " + (dir_ / "dr.tum").string();
  EXPECT_EQ(RunApp("--bag " + (dir_ / "missing.bag").string() + " --ref " + kData + "ref.tum" + out,
                   log, kDeadReckon),
            1);
  EXPECT_NE(ReadAll(log).find("missing.bag"), std::string::npos) << ReadAll(log);
  EXPECT_EQ(RunApp("--bag x.bag --ref " + kData + "ref.tum --axis \"1 0\"" + out, log, kDeadReckon),
            2);
  EXPECT_NE(ReadAll(log).find("--axis"), std::string::npos) << ReadAll(log);
  EXPECT_EQ(RunApp("--bag x.bag --ref " + kData + "ref.tum --acc_unit km" + out, log, kDeadReckon),
            2);
  EXPECT_NE(ReadAll(log).find("--acc_unit"), std::string::npos) << ReadAll(log);
  EXPECT_EQ(RunApp("--ref " + kData + "ref.tum" + out, log, kDeadReckon), 2);
  EXPECT_FALSE(fs::exists(dir_ / "dr.tum"));
}

}  // namespace
