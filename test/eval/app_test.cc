// Runs the ealio_eval tool end to end, when it has been built next to the tests.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

const std::string kApp = std::string(EALIO_BINARY_DIR) + "/apps/ealio_eval";
const std::string kData = std::string(EALIO_SOURCE_DIR) + "/test/data/eval/";

int RunApp(const std::string& args, const fs::path& log) {
  const int status = std::system((kApp + " " + args + " > " + log.string() + " 2>&1").c_str());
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

TEST_F(EvalApp, BadInputGivesOneMessageAndExitCodeOne) {
  const fs::path log = dir_ / "log.txt";
  EXPECT_EQ(RunApp("--est " + (dir_ / "missing.tum").string() + " --ref " + kData + "ref.tum", log),
            1);
  EXPECT_NE(ReadAll(log).find("missing.tum"), std::string::npos) << ReadAll(log);
  std::ofstream(dir_ / "bad.tum") << "0 1 2 3 0 0 0 1\n1 1 2\n";
  EXPECT_EQ(RunApp("--est " + (dir_ / "bad.tum").string() + " --ref " + kData + "ref.tum", log), 1);
  EXPECT_NE(ReadAll(log).find("bad.tum:2"), std::string::npos) << ReadAll(log);
  EXPECT_EQ(RunApp("--est " + kData + "est.tum --ref " + kData + "ref.tum --t_offset 50", log), 1);
  EXPECT_NE(ReadAll(log).find("no matching timestamps"), std::string::npos) << ReadAll(log);
  EXPECT_EQ(RunApp("--est " + kData + "est.tum --ref " + kData + "ref.tum --align affine", log), 1);
  EXPECT_EQ(RunApp("--est " + kData + "est.tum", log), 1);
}

}  // namespace
