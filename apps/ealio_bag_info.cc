// Prints a summary of a bag, like `rosbag info` (`ros2 bag info` for a rosbag2), with LiDAR
// statistics; or, with --suggest-config, the configuration ealio_run would infer for it (its
// config_used.yaml).
//   ealio_bag_info --bag PATH [--suggest-config [--lidar_topic T] [--imu_topic T]]
//   (PATH: a ROS1 .bag, a rosbag2 folder, a .db3 or an .mcap)
#include <cstdio>

#include <gflags/gflags.h>

#include "apps/flags.h"
#include "io/bag_info.h"
#include "io/config_dir.h"
#include "io/io_error.h"
#include "lio/config_inference.h"

DEFINE_string(bag, "",
              "the bag to summarise: a ROS1 bag (format 2.0), a rosbag2 folder, a .db3 or an "
              ".mcap");
DEFINE_bool(suggest_config, false,
            "print the configuration ealio_run infers for the bag (--suggest-config too)");
DEFINE_string(lidar_topic, "", "with --suggest-config: the LiDAR topic (default: inferred)");
DEFINE_string(imu_topic, "", "with --suggest-config: the IMU topic (default: inferred)");

namespace {

// The config on stdout (to redirect into a file), what was inferred on stderr.
int SuggestConfig() {
  try {
    const ealio::lio::ResolvedConfig r = ealio::lio::ResolveConfig(
        {FLAGS_bag, "", FLAGS_lidar_topic, FLAGS_imu_topic, {}, ealio::io::ShippedConfigDir()});
    std::fputs(ealio::lio::DescribeInference(r).c_str(), stderr);
    std::fputs(r.yaml.c_str(), stdout);
    return 0;
  } catch (const ealio::io::IoError& e) {
    std::fprintf(stderr, "ealio_bag_info: %s: %s\n", ealio::io::ToString(e.code()), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ealio_bag_info: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  ealio::apps::ParseFlags(&argc, &argv, "ealio_bag_info --bag PATH [--suggest-config]", __FILE__);
  if (FLAGS_bag.empty()) {
    std::fprintf(stderr, "ealio_bag_info: --bag PATH is required\n");
    return 2;
  }
  if (FLAGS_suggest_config) return SuggestConfig();
  try {
    const ealio::io::BagInfo info = ealio::io::ReadBagInfo(FLAGS_bag);
    std::printf("path:      %s\nformat:    %s\n", info.path.c_str(), info.format.c_str());
    std::printf("size:      %.1f MB%s\n", info.size_bytes / 1e6,
                info.indexed ? "" : " (no index: read sequentially)");
    std::printf("start:     %.6f\nend:       %.6f\nduration:  %.3f s\nmessages:  %llu\n",
                info.begin, info.end, info.end - info.begin,
                static_cast<unsigned long long>(info.messages));
    std::printf("topics:\n");
    for (const auto& t : info.topics) {
      std::printf("  %-24s %8llu msgs  %-30s", t.topic.c_str(),
                  static_cast<unsigned long long>(t.count), t.type.c_str());
      if (t.count > 1) std::printf(" %.1f Hz", (t.count - 1) / std::max(t.last - t.first, 1e-9));
      if (!t.serialization.empty()) std::printf("  serialization: %s", t.serialization.c_str());
      std::printf("\n");
      if (t.lidar) {
        std::printf("    points/scan min %llu mean %.1f max %llu; point-time span %.4f..%.4f s",
                    static_cast<unsigned long long>(t.points_min), t.points_mean,
                    static_cast<unsigned long long>(t.points_max), t.span_min, t.span_max);
        if (t.scans_without_point_time) {
          std::printf(" (%llu scans without per-point time)",
                      static_cast<unsigned long long>(t.scans_without_point_time));
        }
        std::printf("\n");
      }
      if (!t.fields.empty()) {
        std::printf("    fields: %s\n    input.point_time auto reads: %s\n", t.fields.c_str(),
                    t.auto_point_time.c_str());
      }
    }
  } catch (const ealio::io::IoError& e) {
    std::fprintf(stderr, "ealio_bag_info: %s: %s\n", ealio::io::ToString(e.code()), e.what());
    return 1;
  }
  return 0;
}
