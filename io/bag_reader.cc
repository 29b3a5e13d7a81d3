#include "io/bag_reader.h"

#include <algorithm>
#include <map>

#include "io/bag_source.h"
#include "io/io_error.h"
#include "io/livox_message.h"
#include "io/message_decode.h"

namespace ealio::io {

struct BagReader::Impl {
  std::string path;
  BagReaderParams params;
  std::unique_ptr<BagSource> source;
  std::map<std::string, MessageType> expected;  // topic -> configured type
  std::map<std::string, bool> seen;
  BagStats stats;
  std::vector<std::string> warnings;
  std::uint64_t index = 0;

  void Warn(const std::string& w) {
    if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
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
    if (c.type != DataTypeName(want) || c.md5sum != Md5Sum(want)) {
      throw IoError(IoErrorCode::kWrongType, "bag '" + path + "': topic " + c.topic + " has type " +
                                                 c.type + " (md5 " + c.md5sum + "), expected " +
                                                 DataTypeName(want));
    }
    seen[c.topic] = true;
  }

  void CheckMissing() const {
    for (const auto& [topic, type] : expected) {
      if (!seen.count(topic)) {
        throw IoError(IoErrorCode::kTopicMissing,
                      "bag '" + path + "' has no topic " + topic + "; its topics: " + TopicList());
      }
    }
  }

  void Convert(SourceMessage& raw, BagMessage* msg) {
    const std::string& topic = raw.connection->topic;
    const std::string what =
        "bag '" + path + "' topic " + topic + " message " + std::to_string(index);
    msg->topic = topic;
    msg->stamp = static_cast<double>(raw.time_ns) * 1e-9;
    switch (expected.at(topic)) {
      case MessageType::kImu:
        msg->kind = BagMessageKind::kImu;
        msg->imu = DecodeImu(raw.data, params.imu_acc_scale, what);
        ++stats.imu;
        break;
      case MessageType::kPoseStamped:
        msg->kind = BagMessageKind::kPose;
        msg->pose = DecodePose(raw.data, what);
        ++stats.poses;
        break;
      case MessageType::kLivoxCustom:
        msg->kind = BagMessageKind::kLidar;
        msg->scan =
            DecodeLivoxCloud(DecodeLivox(raw.data, what), what, &stats.points_dropped_nonfinite);
        CountScan(msg->scan);
        break;
      case MessageType::kPointCloud2: {
        msg->kind = BagMessageKind::kLidar;
        CloudDecodeStats cs;
        msg->scan = DecodeCloud(DecodePointCloud2(raw.data, what), params.cloud, what, &cs);
        stats.points_dropped_nonfinite += cs.points_dropped_nonfinite;
        if (!cs.has_point_time) {
          ++stats.scans_without_point_time;
          Warn("topic " + topic +
               ": PointCloud2 without per-point time; scans are taken as "
               "instantaneous");
        }
        CountScan(msg->scan);
        break;
      }
      case MessageType::kOdometry:
        break;
    }
  }

  void CountScan(const LidarScan& scan) {
    ++stats.scans;
    stats.points += scan.points.size();
  }
};

BagReader::BagReader(const std::string& path, const BagReaderParams& params)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->params = params;
  if (!params.lidar_topic.empty()) {
    impl_->expected[params.lidar_topic] = params.lidar_format == LidarFormat::kLivoxCustom
                                              ? MessageType::kLivoxCustom
                                              : MessageType::kPointCloud2;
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
  SourceMessage raw;
  if (!impl_->source->Next(&raw)) {
    impl_->CheckMissing();
    return false;
  }
  if (!impl_->seen.count(raw.connection->topic)) impl_->CheckType(*raw.connection);
  impl_->Convert(raw, msg);
  ++impl_->index;
  return true;
}

const BagStats& BagReader::stats() const { return impl_->stats; }
const std::vector<std::string>& BagReader::warnings() const { return impl_->warnings; }

namespace {

// Every message's `member` of the `kind` the params select, in the reader's order.
template <typename T>
std::vector<T> ReadStream(const std::string& path, const BagReaderParams& params,
                          BagMessageKind kind, T BagMessage::*member) {
  BagReader reader(path, params);
  std::vector<T> out;
  BagMessage msg;
  while (reader.Next(&msg)) {
    if (msg.kind == kind) out.push_back(msg.*member);
  }
  return out;
}

}  // namespace

std::vector<ImuSample> ReadImuStream(const std::string& path, const std::string& topic,
                                     double acc_scale) {
  BagReaderParams params;
  params.lidar_topic.clear();
  params.imu_topic = topic;
  params.imu_acc_scale = acc_scale;
  return ReadStream(path, params, BagMessageKind::kImu, &BagMessage::imu);
}

std::vector<StampedPose> ReadPoseStream(const std::string& path, const std::string& topic) {
  BagReaderParams params;
  params.lidar_topic.clear();
  params.imu_topic.clear();
  params.gt_topic = topic;
  return ReadStream(path, params, BagMessageKind::kPose, &BagMessage::pose);
}

}  // namespace ealio::io
