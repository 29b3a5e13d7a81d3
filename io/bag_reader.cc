#include "io/bag_reader.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "io/bag_source.h"
#include "io/io_error.h"
#include "io/livox_message.h"
#include "io/message_decode.h"
#include "io/stamp_check.h"

namespace ealio::io {
namespace {

// Findings of one kind listed one by one before they are only counted (in BagStats).
constexpr int kMaxListedWarnings = 20;
// Messages of one topic in a row that do not decode: past this it is no longer damage but a
// wrong configuration or a foreign layout, and the reader stops with the last error.
constexpr int kMaxBadMessagesInARow = 20;

void ShiftTimes(double offset, LidarScan* scan) {
  scan->time_begin += offset;
  scan->time_end += offset;
  for (LidarPoint& p : scan->points) p.time += offset;
}

}  // namespace

MessageType LidarMessageType(LidarFormat format) {
  return format == LidarFormat::kLivoxCustom ? MessageType::kLivoxCustom
                                             : MessageType::kPointCloud2;
}

void DecodeMessage(MessageType type, const BagReaderParams& params, const std::string& what,
                   std::vector<std::uint8_t>* bytes, BagMessage* msg, BagStats* stats) {
  switch (type) {
    case MessageType::kImu:
      msg->kind = BagMessageKind::kImu;
      msg->imu = DecodeImu(*bytes, params.imu_acc_scale, what);
      break;
    case MessageType::kPoseStamped:
      msg->kind = BagMessageKind::kPose;
      msg->pose = DecodePose(*bytes, what);
      break;
    case MessageType::kLivoxCustom:
      msg->kind = BagMessageKind::kLidar;
      msg->scan =
          DecodeLivoxCloud(DecodeLivox(*bytes, what), what, &stats->points_dropped_nonfinite);
      break;
    case MessageType::kPointCloud2: {
      msg->kind = BagMessageKind::kLidar;
      CloudDecodeStats cs;
      msg->scan = DecodeCloud(DecodePointCloud2(*bytes, what), params.cloud, what, &cs);
      stats->points_dropped_nonfinite += cs.points_dropped_nonfinite;
      if (!cs.has_point_time) ++stats->scans_without_point_time;
      break;
    }
    case MessageType::kOdometry:
      break;
  }
  if (msg->kind == BagMessageKind::kLidar && params.lidar_time_offset != 0.0) {
    ShiftTimes(params.lidar_time_offset, &msg->scan);
  }
}

struct BagReader::Impl {
  std::string path;
  BagReaderParams params;
  std::unique_ptr<BagSource> source;
  std::map<std::string, MessageType> expected;  // topic -> configured type
  std::map<std::string, bool> seen;
  BagStats stats;
  std::vector<std::string> warnings;
  std::map<std::string, int> listed;        // kind of finding -> how many so far
  std::map<std::string, int> bad_in_a_row;  // topic -> messages that did not decode
  StampGate gate;

  void Warn(const std::string& w) {
    if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
  }

  // A finding about one message: listed up to kMaxListedWarnings of its kind, then counted.
  void WarnListed(const std::string& kind, const std::string& w) {
    int& n = listed[kind];
    if (n < kMaxListedWarnings) warnings.push_back(w);
    if (n == kMaxListedWarnings) {
      warnings.push_back("bag '" + path + "': further " + kind + " are not listed");
    }
    ++n;
  }

  void TakeDamage() {
    for (const std::string& d : source->TakeDamage()) {
      ++stats.damage_skipped;
      WarnListed("damaged records", d);
    }
  }

  // A message named by its topic and record time, the way a user finds it (rosbag info,
  // rqt_bag), not by its position among every topic's messages.
  std::string Where(const std::string& topic, double record) const {
    std::ostringstream ss;
    ss.precision(15);
    ss << "bag '" << path << "' topic " << topic << " at t=" << record;
    return ss.str();
  }

  std::string TopicList() const {
    std::string list;
    for (const BagConnection& c : source->Connections()) {
      if (list.find(c.topic + " (") != std::string::npos) continue;
      list += (list.empty() ? "" : ", ") + c.topic + " (" + c.type + ")";
    }
    return list.empty() ? "none" : list;
  }

  void CheckType(const BagConnection& c) {
    const MessageType want = expected.at(c.topic);
    if (!CarriesType(want, c.type, c.md5sum)) {
      throw IoError(IoErrorCode::kWrongType, "bag '" + path + "': topic " + c.topic + " has type " +
                                                 c.type + " (md5 " + c.md5sum + "), expected " +
                                                 DataTypeName(want));
    }
    seen[c.topic] = true;
  }

  void CheckMissing() const {
    if (source->Connections().empty()) {  // not one topic: naming a missing one would mislead
      throw IoError(IoErrorCode::kTopicMissing,
                    "bag '" + path + "' holds no topics at all (an empty or cut bag)");
    }
    for (const auto& [topic, type] : expected) {
      if (!seen.count(topic)) {
        throw IoError(IoErrorCode::kTopicMissing,
                      "bag '" + path + "' has no topic " + topic + "; its topics: " + TopicList());
      }
    }
  }

  // Decodes `raw` into *msg; false for a message that does not decode, which is skipped
  // with a warning (one bad message costs that message) unless too many in a row do.
  bool Convert(SourceMessage& raw, BagMessage* msg) {
    const std::string& topic = raw.connection->topic;
    msg->topic = topic;
    msg->stamp = static_cast<double>(raw.time_ns) * 1e-9;
    const std::string what = Where(topic, msg->stamp);
    try {
      Decode(raw, what, msg);
    } catch (const IoError& e) {
      if (e.code() != IoErrorCode::kBadMessage && e.code() != IoErrorCode::kCorrupt) throw;
      if (++bad_in_a_row[topic] >= kMaxBadMessagesInARow) {
        throw IoError(e.code(), std::string(e.what()) + " (" + std::to_string(bad_in_a_row[topic]) +
                                    " messages of " + topic + " in a row do not decode)");
      }
      ++stats.messages_skipped;
      WarnListed("undecodable messages", std::string(e.what()) + "; message skipped");
      return false;
    }
    bad_in_a_row[topic] = 0;
    return true;
  }

  void Decode(SourceMessage& raw, const std::string& what, BagMessage* msg) {
    if (!raw.error.empty()) throw IoError(IoErrorCode::kCorrupt, what + ": " + raw.error);
    const std::string& topic = raw.connection->topic;
    const std::uint64_t without_time = stats.scans_without_point_time;
    DecodeMessage(expected.at(topic), params, what, &raw.data, msg, &stats);
    if (stats.scans_without_point_time > without_time) {
      Warn("topic " + topic +
           ": PointCloud2 without per-point time; scans are taken as "
           "instantaneous (no undistortion: expect a worse trajectory while moving)");
    }
  }

  // Judges a decoded message's times against its neighbours; false to drop it.
  bool Admit(BagMessage* msg) {
    double stamp = msg->stamp;
    if (msg->kind == BagMessageKind::kImu) stamp = msg->imu.time;
    if (msg->kind == BagMessageKind::kPose) stamp = msg->pose.time;
    if (msg->kind == BagMessageKind::kLidar) {
      const std::uint64_t dropped = DropPointTimeOutliers(&msg->scan);
      if (dropped > 0) {
        stats.points_dropped_time += dropped;
        WarnListed("point-time findings",
                   Where(msg->topic, msg->stamp) + ": " + std::to_string(dropped) +
                       " points timed over 1 s from the scan's median point time dropped");
      }
      stamp = msg->scan.time_end;
    }
    const StampGate::Verdict verdict = gate.Judge(msg->topic, stamp, msg->stamp);
    if (verdict == StampGate::Verdict::kAccept) return true;
    std::ostringstream ss;
    ss.precision(15);
    ss << Where(msg->topic, msg->stamp) << ": stamp " << stamp << " is " << gate.last_jump()
       << " s off the topic's clock (judged against the bag's record times of its neighbours)";
    if (verdict == StampGate::Verdict::kClockBroken) {
      throw IoError(IoErrorCode::kCorrupt,
                    ss.str() + ", and the messages after it agree: the clock jumped by more " +
                        "than an hour without the recording pausing, which cannot be bridged");
    }
    if (verdict == StampGate::Verdict::kClockJumped) {
      Warn(ss.str() + "; the messages after it agree, so the clock jumped: followed from here");
      return true;
    }
    ++stats.stamps_dropped;
    WarnListed("outlier stamps", ss.str() + "; message dropped");
    return false;
  }

  void Count(const BagMessage& msg) {
    if (msg.kind == BagMessageKind::kImu) ++stats.imu;
    if (msg.kind == BagMessageKind::kPose) ++stats.poses;
    if (msg.kind == BagMessageKind::kLidar) {
      ++stats.scans;
      stats.points += msg.scan.points.size();
    }
  }
};

BagReader::BagReader(const std::string& path, const BagReaderParams& params)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->params = params;
  if (!params.lidar_topic.empty()) {
    impl_->expected[params.lidar_topic] = LidarMessageType(params.lidar_format);
  }
  if (!params.imu_topic.empty()) impl_->expected[params.imu_topic] = MessageType::kImu;
  if (!params.gt_topic.empty()) impl_->expected[params.gt_topic] = MessageType::kPoseStamped;
  std::vector<std::string> topics;
  for (const auto& e : impl_->expected) topics.push_back(e.first);
  if (topics.empty()) {
    throw IoError(IoErrorCode::kTopicMissing, "bag '" + path + "': no topic configured");
  }
  impl_->source = OpenBagSource(path, topics, SourceWindow{params.start, params.duration});
  impl_->stats.indexed = impl_->source->indexed();
  if (!impl_->stats.indexed) {
    impl_->Warn("bag '" + path + "' has no usable index; reading it sequentially");
    return;
  }
  for (const BagConnection& c : impl_->source->Connections()) {
    if (impl_->expected.count(c.topic)) impl_->CheckType(c);
  }
  impl_->CheckMissing();
}

BagReader::~BagReader() = default;

bool BagReader::Next(BagMessage* msg) {
  for (;;) {
    SourceMessage raw;
    const bool more = impl_->source->Next(&raw);
    impl_->TakeDamage();
    if (!more) {
      impl_->CheckMissing();
      return false;
    }
    if (!impl_->seen.count(raw.connection->topic)) impl_->CheckType(*raw.connection);
    if (!impl_->Convert(raw, msg) || !impl_->Admit(msg)) continue;
    impl_->Count(*msg);
    return true;
  }
}

const BagStats& BagReader::stats() const { return impl_->stats; }
const std::vector<std::string>& BagReader::warnings() const { return impl_->warnings; }

namespace {

// Every message's `member` of the `kind` the params select, in the reader's order.
template <typename T>
std::vector<T> ReadStream(const std::string& path, const BagReaderParams& params,
                          BagMessageKind kind, T BagMessage::*member,
                          std::vector<std::string>* warnings) {
  BagReader reader(path, params);
  std::vector<T> out;
  BagMessage msg;
  while (reader.Next(&msg)) {
    if (msg.kind == kind) out.push_back(msg.*member);
  }
  if (warnings)
    warnings->insert(warnings->end(), reader.warnings().begin(), reader.warnings().end());
  return out;
}

}  // namespace

std::vector<ImuSample> ReadImuStream(const std::string& path, const std::string& topic,
                                     double acc_scale, std::vector<std::string>* warnings) {
  BagReaderParams params;
  params.lidar_topic.clear();
  params.imu_topic = topic;
  params.imu_acc_scale = acc_scale;
  return ReadStream(path, params, BagMessageKind::kImu, &BagMessage::imu, warnings);
}

std::vector<StampedPose> ReadPoseStream(const std::string& path, const std::string& topic,
                                        std::vector<std::string>* warnings) {
  BagReaderParams params;
  params.lidar_topic.clear();
  params.imu_topic.clear();
  params.gt_topic = topic;
  return ReadStream(path, params, BagMessageKind::kPose, &BagMessage::pose, warnings);
}

}  // namespace ealio::io
