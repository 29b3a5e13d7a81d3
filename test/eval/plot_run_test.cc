// Runs scripts/plot_run.py on a small generated run folder. Skipped (with the reason) when
// /usr/bin/python3 cannot import matplotlib.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include <gtest/gtest.h>

#include "eval/evaluate.h"
#include "eval/report.h"
#include "io/trajectory.h"
#include "test_util.h"

namespace ealio::eval {
namespace {

namespace fs = std::filesystem;

const std::string kScript = std::string(EALIO_SOURCE_DIR) + "/scripts/plot_run.py";

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool HaveMatplotlib() {
  return Shell("/usr/bin/python3 -c 'import numpy, matplotlib' >/dev/null 2>&1") == 0;
}

fs::path MakeDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ealio_plot_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteScans(const fs::path& path, int n) {
  std::ofstream out(path);
  out << std::fixed << std::setprecision(6);
  out << "time,s_r,s_t,s_struct,s_angle,s_deg,gated,points,t_total_ms\n";
  for (int k = 0; k < n; ++k) {
    const double s = 0.5 + 0.4 * std::sin(0.2 * k);
    out << 1.7e9 + 0.1 * k << "," << s << "," << 0.9 << "," << 0.5 * (s + 0.9) << "," << 0.8 << ","
        << 0.6 * s + 0.3 << "," << (s < 0.3 ? 1 : 0) << ",1000,12.5\n";
  }
}

// Binary PCD, fields x y z intensity (float32), as io/ writes maps.
void WritePcd(const fs::path& path, int n) {
  std::ofstream out(path, std::ios::binary);
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
      << "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " << n << "\nHEIGHT 1\n"
      << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  for (int k = 0; k < n; ++k) {
    const float v[4] = {static_cast<float>(25.0 * std::cos(0.01 * k)),
                        static_cast<float>(18.0 * std::sin(0.013 * k)),
                        static_cast<float>(std::sin(0.05 * k)), 10.0f};
    out.write(reinterpret_cast<const char*>(v), sizeof(v));
  }
}

TEST(PlotRun, WritesEveryPlotOfARunFolder) {
  if (!HaveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 cannot import numpy and matplotlib";
  const fs::path dir = MakeDir("run");
  const auto ref = testing::Loop(150);
  auto est = ref;
  for (std::size_t k = 0; k < est.size(); ++k) est[k].p.x() += 0.002 * k;
  io::WriteTum((dir / "trajectory.tum").string(), est);
  io::WriteTum((dir / "ground_truth.tum").string(), ref);
  WritePerPoseCsv((dir / "ape_per_pose.csv").string(), Evaluate(est, ref));
  WriteScans(dir / "scans.csv", 150);
  WritePcd(dir / "map.pcd", 3000);
  ASSERT_EQ(Shell("/usr/bin/python3 " + kScript + " " + dir.string() + " > " +
                  (dir / "log.txt").string() + " 2>&1"),
            0);
  for (const char* png : {"trajectory_top.png", "ape_time.png", "scores.png", "map_top.png"}) {
    EXPECT_TRUE(fs::exists(dir / png)) << png;
    EXPECT_GT(fs::exists(dir / png) ? fs::file_size(dir / png) : 0, 1000u) << png;
  }
}

TEST(PlotRun, SuiteModeWritesGroupedBars) {
  if (!HaveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 cannot import numpy and matplotlib";
  const fs::path dir = MakeDir("suite");
  ErrorStats s;
  for (const char* seq : {"1005-00", "1018-04"}) {
    for (const char* mode : {"baseline", "angle", "full"}) {
      s.rmse += 0.1;
      AppendApeTableRow((dir / "ape_table.csv").string(), seq, mode, s);
    }
  }
  ASSERT_EQ(Shell("/usr/bin/python3 " + kScript + " --suite " + dir.string() + " >/dev/null"), 0);
  EXPECT_TRUE(fs::exists(dir / "ape_suite.png"));
}

TEST(PlotRun, BadInputFailsAndMissingMatplotlibSkips) {
  if (!HaveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 cannot import numpy and matplotlib";
  const fs::path dir = MakeDir("bad");
  EXPECT_NE(Shell("/usr/bin/python3 " + kScript + " " + dir.string() + " 2>/dev/null"), 0);
  std::ofstream(dir / "trajectory.tum") << "1 2 3\n";  // malformed line
  EXPECT_NE(Shell("/usr/bin/python3 " + kScript + " " + dir.string() + " 2>/dev/null"), 0);
  // A matplotlib that cannot be imported: the script says "skipped" and exits 0.
  const fs::path fake = dir / "fake" / "matplotlib";
  fs::create_directories(fake);
  std::ofstream(fake / "__init__.py") << "raise ImportError('not installed here')\n";
  const fs::path log = dir / "skip.txt";
  EXPECT_EQ(Shell("PYTHONPATH=" + (dir / "fake").string() + " /usr/bin/python3 " + kScript + " " +
                  dir.string() + " > " + log.string()),
            0);
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  EXPECT_NE(line.find("skipped"), std::string::npos) << line;
}

}  // namespace
}  // namespace ealio::eval
