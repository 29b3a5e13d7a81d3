// Prints a summary of a bag, like `rosbag info` (`ros2 bag info` for a rosbag2), with LiDAR
// statistics.
//   ealio_bag_info --bag PATH   (a ROS1 .bag, a rosbag2 folder, a .db3 or an .mcap)
#include <cstdio>

#include <gflags/gflags.h>

#include "apps/flags.h"
#include "io/bag_info.h"
#include "io/io_error.h"

DEFINE_string(bag, "",
              "the bag to summarise: a ROS1 bag (format 2.0), a rosbag2 folder, a .db3 or an "
              ".mcap");

int main(int argc, char** argv) {
  ealio::apps::ParseFlags(&argc, &argv, "ealio_bag_info --bag PATH", __FILE__);
  if (FLAGS_bag.empty()) {
    std::fprintf(stderr, "ealio_bag_info: --bag PATH is required\n");
    return 2;
  }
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
