// Every tool's --help: its usage and its own flags, none of gflags' internal ones, exit 0.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test/common/run_command.h"

namespace ealio {
namespace {

struct Tool {
  const char* name;
  std::vector<const char*> flags;  // some of its own
};

TEST(Help, PrintsTheToolsOwnFlagsAndUsage) {
  const std::vector<Tool> tools = {
      {"ealio_run", {"--bag", "--config", "--out", "--mode", "--threads", "--progress"}},
      {"ealio_sim", {"--scene", "--sensor", "--suite", "--seed"}},
      {"ealio_eval", {"--est", "--ref", "--align", "--delta"}},
      {"ealio_dead_reckon", {"--bag", "--ref", "--axis"}},
      {"ealio_bag_info", {"--bag"}},
      {"ealio_map_eval", {"--map", "--sequence", "--scans"}},
      {"ealio_scan_degeneracy", {"--clouds", "--poses", "--fov_deg"}},
  };
  for (const Tool& tool : tools) {
    for (const char* ask : {"--help", "-h"}) {
      const testing::CommandResult r =
          testing::RunCommand(std::string(EALIO_BINARY_DIR) + "/apps/" + tool.name + " " + ask);
      EXPECT_EQ(r.exit_code, 0) << tool.name << "\n" << r.output;
      EXPECT_EQ(r.output.rfind("usage: ", 0), 0u) << tool.name << "\n" << r.output;
      for (const char* flag : tool.flags) {
        EXPECT_NE(r.output.find(std::string("  ") + flag + " ("), std::string::npos)
            << tool.name << " " << flag << "\n"
            << r.output;
      }
      for (const char* internal : {"flagfile", "tab_completion", "helpmatch", "gflags"}) {
        EXPECT_EQ(r.output.find(internal), std::string::npos) << tool.name << " " << internal;
      }
    }
  }
}

}  // namespace
}  // namespace ealio
