#include "io/bag_source.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/io_error.h"
#include "io/ros2_source.h"

namespace ealio::io {
namespace {

bool Selected(const std::vector<std::string>& topics, const std::string& topic) {
  return topics.empty() || std::find(topics.begin(), topics.end(), topic) != topics.end();
}

std::uint64_t ToNs(double seconds) {
  return seconds <= 0.0 ? 0 : static_cast<std::uint64_t>(std::llround(seconds * 1e9));
}

class IndexedSource : public BagSource {
 public:
  IndexedSource(const std::string& path, const std::vector<std::string>& topics,
                const SourceWindow& window)
      : reader_(path) {
    std::uint64_t start = 0, end = 0;
    WindowRange(window, reader_.begin_ns(), &start, &end);
    reader_.Select([&](const BagConnection& c) { return Selected(topics, c.topic); }, start, end);
  }

  bool Next(SourceMessage* msg) override {
    RawBagMessage raw;
    if (!reader_.Next(&raw)) return false;
    msg->connection = raw.connection;
    msg->time_ns = raw.time_ns;
    msg->data = std::move(raw.data);
    return true;
  }

  std::vector<BagConnection> Connections() const override {
    std::vector<BagConnection> out;
    for (const auto& c : reader_.connections()) out.push_back(c.second);
    return out;
  }
  bool indexed() const override { return true; }
  std::vector<std::string> TakeDamage() override { return reader_.TakeDamage(); }

 private:
  BagIndexReader reader_;
};

class ScanningSource : public BagSource {
 public:
  ScanningSource(const std::string& path, const std::vector<std::string>& topics,
                 const SourceWindow& window)
      : scanner_(path), topics_(topics), window_(window) {}

  bool Next(SourceMessage* msg) override {
    RawBagMessage raw;
    while (scanner_.Next(&raw)) {
      if (!begin_set_) {
        begin_ns_ = raw.time_ns;
        begin_set_ = true;
      }
      const std::uint64_t start = begin_ns_ + ToNs(window_.start);
      if (!Selected(topics_, raw.connection->topic) || raw.time_ns < start) continue;
      if (window_.duration > 0 && raw.time_ns > start + ToNs(window_.duration)) continue;
      msg->connection = raw.connection;
      msg->time_ns = raw.time_ns;
      msg->data = std::move(raw.data);
      return true;
    }
    return false;
  }

  std::vector<BagConnection> Connections() const override {
    std::vector<BagConnection> out;
    for (const auto& c : scanner_.connections()) out.push_back(c.second);
    return out;
  }
  bool indexed() const override { return false; }

 private:
  BagRecordScanner scanner_;
  std::vector<std::string> topics_;
  SourceWindow window_;
  std::uint64_t begin_ns_ = 0;
  bool begin_set_ = false;
};

}  // namespace

void WindowRange(const SourceWindow& window, std::uint64_t begin_ns, std::uint64_t* start_ns,
                 std::uint64_t* end_ns) {
  *start_ns = std::max<std::uint64_t>(begin_ns + ToNs(window.start), 1);
  *end_ns = window.duration > 0 ? *start_ns + ToNs(window.duration)
                                : std::numeric_limits<std::uint64_t>::max();
}

std::unique_ptr<BagSource> OpenBagSource(const std::string& path,
                                         const std::vector<std::string>& topics,
                                         const SourceWindow& window) {
  if (std::unique_ptr<BagSource> ros2 = OpenRos2Source(path, topics, window)) return ros2;
  CheckBagMagic(path);
  try {
    return std::make_unique<IndexedSource>(path, topics, window);
  } catch (const IoError&) {
    // No complete, consistent index (the writer was killed, the file is cut or damaged):
    // the scanner reads what the chunks hold, in file order, and reports the damage there.
  }
  return std::make_unique<ScanningSource>(path, topics, window);
}

}  // namespace ealio::io
