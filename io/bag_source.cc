#include "io/bag_source.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "io/io_error.h"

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
      : path_(path) {
    try {
      bag_.open(path, rosbag::bagmode::Read);
      rosbag::View all(bag_);
      for (const rosbag::ConnectionInfo* c : all.getConnections()) {
        if (connections_.count(c->id)) continue;
        connections_[c->id] = BagConnection{c->id, c->topic, c->datatype, c->md5sum, c->msg_def};
      }
      ros::Time begin = all.size() ? all.getBeginTime() : ros::TIME_MIN;
      ros::Time start, end = ros::TIME_MAX;
      start.fromNSec(std::max<std::uint64_t>(begin.toNSec() + ToNs(window.start), 1));
      if (window.duration > 0) end.fromNSec(start.toNSec() + ToNs(window.duration));
      const std::vector<std::string> wanted = topics;
      view_ = std::make_unique<rosbag::View>(
          bag_, [wanted](const rosbag::ConnectionInfo* c) { return Selected(wanted, c->topic); },
          start, end);
      it_ = view_->begin();
    } catch (const std::exception& e) {
      throw IoError(IoErrorCode::kCorrupt, "bag '" + path + "' cannot be read: " + e.what());
    }
  }

  bool Next(SourceMessage* msg) override {
    try {
      if (it_ == view_->end()) return false;
      const rosbag::MessageInstance& m = *it_;
      const auto conn = std::find_if(connections_.begin(), connections_.end(), [&](const auto& c) {
        return c.second.topic == m.getTopic() && c.second.md5sum == m.getMD5Sum();
      });
      msg->connection = &conn->second;
      msg->time_ns = m.getTime().toNSec();
      msg->data.resize(m.size());
      ros::serialization::OStream s(msg->data.data(), static_cast<std::uint32_t>(msg->data.size()));
      m.write(s);
      ++it_;
      ++count_;
      return true;
    } catch (const std::exception& e) {
      throw IoError(IoErrorCode::kCorrupt, "bag '" + path_ + "': message " +
                                               std::to_string(count_) +
                                               " of the selection cannot be read: " + e.what());
    }
  }

  std::vector<BagConnection> Connections() const override {
    std::vector<BagConnection> out;
    for (const auto& c : connections_) out.push_back(c.second);
    return out;
  }
  bool indexed() const override { return true; }

 private:
  std::string path_;
  rosbag::Bag bag_;
  std::map<std::uint32_t, BagConnection> connections_;
  std::unique_ptr<rosbag::View> view_;
  rosbag::View::iterator it_;
  std::uint64_t count_ = 0;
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

std::unique_ptr<BagSource> OpenBagSource(const std::string& path,
                                         const std::vector<std::string>& topics,
                                         const SourceWindow& window) {
  CheckBagMagic(path);
  if (InspectBagLayout(path).complete) {
    return std::make_unique<IndexedSource>(path, topics, window);
  }
  return std::make_unique<ScanningSource>(path, topics, window);
}

}  // namespace ealio::io
