// Where BagReader gets its serialized messages from: the index of a closed bag (time order,
// reads only the chunks of the selected topics), or, for a bag without a usable index (writer
// killed, file truncated, index damaged), the sequential record scanner. Both are in
// bag_format.h. A rosbag2 (folder, .db3 or .mcap; ros2_source.h) is a source too: its CDR
// messages come out in the ROS1 serialization, so nothing after the source tells them apart.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/bag_format.h"

namespace ealio::io {

struct SourceMessage {
  const BagConnection* connection = nullptr;
  std::uint64_t time_ns = 0;  // record time
  std::vector<std::uint8_t> data;
  // Why `data` is empty: the stored message could not be converted to the ROS1 serialization
  // (a CDR message shorter than its fields). The reader treats it as a message that does
  // not decode.
  std::string error;
};

struct SourceWindow {
  double start = 0.0;     // seconds after the bag's first message
  double duration = 0.0;  // <= 0: to the end
};

// The record times [*start_ns, *end_ns] that `window` selects in a bag whose first message
// is at `begin_ns`.
void WindowRange(const SourceWindow& window, std::uint64_t begin_ns, std::uint64_t* start_ns,
                 std::uint64_t* end_ns);

class BagSource {
 public:
  virtual ~BagSource() = default;
  // Next message of the selected topics inside the window; false at the end. Throws IoError.
  virtual bool Next(SourceMessage* msg) = 0;
  // Connections known so far: all of them when indexed, those seen so far when scanning.
  virtual std::vector<BagConnection> Connections() const = 0;
  virtual bool indexed() const = 0;
  // Damage skipped since the last call (a chunk that does not decompress, a bad record), one
  // description each; reading went on past it.
  virtual std::vector<std::string> TakeDamage() { return {}; }
  // What the file is, for a summary: "ROS1 bag 2.0", "rosbag2 sqlite3", "rosbag2 mcap".
  virtual std::string format() const { return "ROS1 bag 2.0"; }
};

// Opens `path` (empty `topics`: all): a ROS1 bag, or a rosbag2 folder, .db3 or .mcap (picked
// by the path: a folder, the extension, else the file's first bytes). Throws IoError
// kFileMissing/kNotABag/kBadVersion, and for rosbag2 kTruncated/kCorrupt.
std::unique_ptr<BagSource> OpenBagSource(const std::string& path,
                                         const std::vector<std::string>& topics,
                                         const SourceWindow& window);

}  // namespace ealio::io
