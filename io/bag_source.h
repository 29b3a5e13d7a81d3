// Where BagReader gets its serialized messages from: the index of a closed bag (time order,
// reads only the chunks of the selected topics), or, for a bag without a usable index (writer
// killed, file truncated, index damaged), the sequential record scanner. Both are in
// bag_format.h.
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
};

struct SourceWindow {
  double start = 0.0;     // seconds after the bag's first message
  double duration = 0.0;  // <= 0: to the end
};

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
};

// Opens `path` (empty `topics`: all). Throws IoError kFileMissing/kNotABag/kBadVersion.
std::unique_ptr<BagSource> OpenBagSource(const std::string& path,
                                         const std::vector<std::string>& topics,
                                         const SourceWindow& window);

}  // namespace ealio::io
