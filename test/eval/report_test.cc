#include "eval/report.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "eval/eval_error.h"
#include "test_util.h"

namespace ealio::eval {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ealio_eval_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

EvalResult Example() {
  const auto ref = testing::Loop(200);
  auto est = ref;
  for (auto& p : est) p.p += Eigen::Vector3d(0.0, 0.0, 0.25);
  EvalParams params;
  params.align = AlignMode::kNone;
  params.rpe.delta = 5.0;
  return Evaluate(est, ref, params);
}

TEST(Report, WritesPerPoseCsvWithOneRowPerPair) {
  const fs::path dir = TempDir("csv");
  const EvalResult r = Example();
  WritePerPoseCsv((dir / "ape_per_pose.csv").string(), r);
  std::ifstream in(dir / "ape_per_pose.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time,x,y,z,ref_x,ref_y,ref_z,trans_error,rot_error_deg");
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::stringstream ss(line);
    std::string cell;
    int cells = 0;
    double last_trans = -1.0;
    while (std::getline(ss, cell, ',')) {
      if (cells == 7) last_trans = std::stod(cell);
      ++cells;
    }
    ASSERT_EQ(cells, 9) << line;
    EXPECT_NEAR(last_trans, 0.25, 1e-9);
  }
  EXPECT_EQ(rows, 200);
}

TEST(Report, ApeJsonHoldsStatsAlignmentAndPairs) {
  const fs::path dir = TempDir("json");
  const EvalResult r = Example();
  WriteApeJson((dir / "ape.json").string(), r, {"est \"a\".tum", "ref.tum"});
  const std::string json = ReadAll(dir / "ape.json");
  for (const char* key :
       {"\"ape_trans\"", "\"ape_rot_deg\"", "\"rmse\": 0.25", "\"matched\": 200",
        "\"mode\": \"none\"", "\"rpe\"", "\"pairs\"", "\"t_max_diff\": 0.01",
        "\"est\": \"est \\\"a\\\".tum\"", "\"median\"", "\"std\"", "\"scale\": 1"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
}

TEST(Report, TableNamesEveryMetric) {
  const std::string table = FormatTable(Example());
  for (const char* key :
       {"APE trans (m)", "APE rot (deg)", "RPE/5m (m)", "rmse", "median", "std", "matched 200"}) {
    EXPECT_NE(table.find(key), std::string::npos) << key << "\n" << table;
  }
}

// A handful of RPE pairs is noise: the table says so and how to get more; many are not.
TEST(Report, FewRpePairsGetAHint) {
  const auto ref = testing::Loop(200);
  EvalParams params;
  params.align = AlignMode::kNone;
  params.rpe.delta = 0.5;
  const EvalResult many = Evaluate(ref, ref, params);
  ASSERT_GE(many.rpe.pairs.size(), 10u);
  EXPECT_EQ(FormatTable(many).find("a shorter --delta"), std::string::npos);
  params.rpe.delta = 20.0;  // a few lengths of it fit in the 20 s loop
  const EvalResult r = Evaluate(ref, ref, params);
  ASSERT_TRUE(r.has_rpe);
  ASSERT_LT(r.rpe.pairs.size(), 10u);
  const std::string table = FormatTable(r);
  EXPECT_NE(table.find("a shorter --delta"), std::string::npos) << table;
}

TEST(Report, ApeTableGetsOneHeaderAndRowsAppended) {
  const fs::path dir = TempDir("table");
  const std::string path = (dir / "ape_table.csv").string();
  ErrorStats s;
  s.rmse = 0.5;
  s.mean = 0.4;
  s.max = 1.25;
  AppendApeTableRow(path, "1018-00", "full", s);
  AppendApeTableRow(path, "1018-00", "baseline", s);
  EXPECT_EQ(ReadAll(path),
            "sequence,mode,rmse,mean,max\n1018-00,full,0.5,0.4,1.25\n1018-00,baseline,0.5,0.4,"
            "1.25\n");
  EXPECT_THROW(AppendApeTableRow(path, "a,b", "full", s), EvalError);
  EXPECT_THROW(AppendApeTableRow(path, "x", "", s), EvalError);
}

TEST(Report, UnwritablePathThrowsNamingIt) {
  const std::string path = "/nonexistent_dir_for_eval/ape.json";
  try {
    WriteApeJson(path, Example(), {});
    FAIL() << "expected EvalError";
  } catch (const EvalError& e) {
    EXPECT_EQ(e.code(), EvalErrorCode::kWriteFailed);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

}  // namespace
}  // namespace ealio::eval
