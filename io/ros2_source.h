// rosbag2 input as a BagSource: a bag folder (metadata.yaml and its .db3 or .mcap files), a
// single .db3 (SQLite) or a single .mcap file. Each CDR message of a type ealio reads is
// converted to the ROS1 serialization of the same message (io/cdr.h) and its connection
// carries the ROS1 type and md5sum, so BagReader decodes it as it decodes a ROS1 bag; other
// types (tf2_msgs/msg/TFMessage, ...) pass through undecoded under their ROS2 name.
// A folder's files are read one after the other (rosbag2 splits a recording in time), the
// window counted from the first message of all of them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/bag_source.h"

namespace ealio::io {

// The source for a rosbag2 at `path`, or nullptr if `path` is none (a ROS1 bag, or not a
// bag at all: OpenBagSource's ROS1 checks name that). Throws IoError as OpenBagSource.
std::unique_ptr<BagSource> OpenRos2Source(const std::string& path,
                                          const std::vector<std::string>& topics,
                                          const SourceWindow& window);

// The storage files of a rosbag2 at `path` in reading order (a .db3 or .mcap path: itself;
// a folder: metadata.yaml's relative_file_paths, or without them its .db3 and .mcap files
// in name order); empty if `path` is no rosbag2.
std::vector<std::string> Ros2StorageFiles(const std::string& path);

}  // namespace ealio::io
