#include "io/bag_probe.h"

#include <algorithm>
#include <map>

#include "io/bag_source.h"
#include "io/io_error.h"
#include "io/message_decode.h"

namespace ealio::io {
namespace {

struct TopicState {
  ProbedTopic info;
  double first = 0.0, last = 0.0;
  bool layout_read = false;
  std::vector<double> acc_norms;
};

// A cut or damaged bag is probed up to the damage, which the run's reader reports again.
bool NextBeforeDamage(BagSource* source, SourceMessage* msg, std::string* damage) {
  try {
    return source->Next(msg);
  } catch (const IoError& e) {
    if (e.code() != IoErrorCode::kTruncated && e.code() != IoErrorCode::kCorrupt) throw;
    *damage = e.what();
    return false;
  }
}

void Classify(const BagConnection& c, ProbedTopic* t) {
  t->topic = c.topic;
  t->type = c.type;
  t->lidar = IsLidarType(c.type);
  t->livox_custom = t->lidar && c.type != DataTypeName(MessageType::kPointCloud2);
  t->imu = IsImuType(c.type);
}

double ShareBehind(const LidarScan& scan) {
  if (scan.points.empty()) return 0.0;
  const auto behind = std::count_if(scan.points.begin(), scan.points.end(),
                                    [](const LidarPoint& p) { return p.p_lidar.x() < 0.0f; });
  return static_cast<double>(behind) / static_cast<double>(scan.points.size());
}

bool HasField(const RawCloud& cloud, const std::string& name) {
  return std::any_of(cloud.fields.begin(), cloud.fields.end(),
                     [&](const CloudField& f) { return f.name == name; });
}

// The input.point_time name of the field `auto` read (CloudDecodeStats::time_field).
std::string PointTimeOf(const std::string& field) {
  for (TimeConvention c : AllTimeConventions()) {
    if (!field.empty() && field == TimeConventionField(c)) return TimeConventionName(c);
  }
  return "none";
}

void ReadLidarLayout(SourceMessage& msg, const std::string& what, ProbedTopic* t) {
  std::uint64_t dropped = 0;
  if (t->livox_custom) {
    t->share_behind = ShareBehind(DecodeLivoxCloud(DecodeLivox(msg.data, what), what, &dropped));
    return;
  }
  const RawCloud cloud = DecodePointCloud2(msg.data, what);
  CloudDecodeStats stats;
  t->share_behind = ShareBehind(DecodeCloud(cloud, {}, what, &stats));
  t->point_time = PointTimeOf(stats.time_field);
  t->livox_fields = HasField(cloud, "tag") && HasField(cloud, "line");
}

void AddMessage(SourceMessage& msg, const std::string& path, TopicState* s,
                std::vector<FrameTransform>* tf) {
  const double t = static_cast<double>(msg.time_ns) * 1e-9;
  ProbedTopic& info = s->info;
  if (info.count++ == 0) s->first = t;
  s->last = std::max(s->last, t);
  const std::string what = "bag '" + path + "' topic " + info.topic;
  try {
    if (info.topic == kTfTopic && info.type == TfDataTypeName()) {
      for (FrameTransform& f : DecodeTfMessage(msg.data, what)) tf->push_back(std::move(f));
    }
    if ((info.lidar || info.imu) && info.frame_id.empty()) {
      info.frame_id = DecodeHeaderFrameId(msg.data, what);
    }
    if (info.lidar && !s->layout_read) {
      ReadLidarLayout(msg, what, &info);
      s->layout_read = true;
    }
    if (info.imu && t - s->first <= kStillSeconds) {
      s->acc_norms.push_back(DecodeImu(msg.data, 1.0, what).acc.norm());
    }
  } catch (const IoError& e) {
    if (e.code() != IoErrorCode::kCorrupt && e.code() != IoErrorCode::kBadMessage) throw;
  }
}

void Finish(TopicState* s) {
  ProbedTopic& info = s->info;
  if (info.count >= 2 && s->last > s->first) info.rate = (info.count - 1) / (s->last - s->first);
  if (!s->acc_norms.empty()) {
    std::vector<double>& v = s->acc_norms;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    info.acc_norm = v[v.size() / 2];
    info.acc_samples = v.size();
  }
}

std::vector<FrameTransform> ReadTfStatic(const std::string& path) {
  std::vector<FrameTransform> out;
  auto source = OpenBagSource(path, {kTfStaticTopic}, SourceWindow{});
  SourceMessage msg;
  std::string damage;
  while (NextBeforeDamage(source.get(), &msg, &damage)) {
    if (msg.connection->type != TfDataTypeName()) continue;
    try {
      for (FrameTransform& f : DecodeTfMessage(msg.data, "bag '" + path + "' topic /tf_static")) {
        out.push_back(std::move(f));
      }
    } catch (const IoError& e) {
      if (e.code() != IoErrorCode::kCorrupt && e.code() != IoErrorCode::kBadMessage) throw;
    }
  }
  return out;
}

}  // namespace

bool IsLidarType(const std::string& type) {
  return type == "livox_ros_driver/CustomMsg" || type == "livox_ros_driver2/CustomMsg" ||
         type == DataTypeName(MessageType::kPointCloud2);
}

bool IsImuType(const std::string& type) { return type == DataTypeName(MessageType::kImu); }

BagProbe ProbeBag(const std::string& path, double seconds) {
  BagProbe probe;
  probe.path = path;
  probe.seconds = seconds;
  auto source = OpenBagSource(path, {}, SourceWindow{0.0, seconds});
  std::map<std::string, TopicState> topics;
  bool tf_static = false;
  SourceMessage msg;
  while (NextBeforeDamage(source.get(), &msg, &probe.damage)) {
    const BagConnection& c = *msg.connection;
    if (c.topic == kTfStaticTopic) {
      tf_static = true;
      continue;
    }
    TopicState& s = topics[c.topic];
    if (s.info.count == 0) Classify(c, &s.info);
    AddMessage(msg, path, &s, &probe.tf);
  }
  // Topics that begin after the window are listed, without messages.
  for (const BagConnection& c : source->Connections()) {
    tf_static = tf_static || c.topic == kTfStaticTopic;
    if (c.topic == kTfStaticTopic || topics.count(c.topic)) continue;
    Classify(c, &topics[c.topic].info);
  }
  for (auto& [name, s] : topics) {
    Finish(&s);
    probe.topics.push_back(s.info);
  }
  if (tf_static) probe.tf_static = ReadTfStatic(path);
  return probe;
}

}  // namespace ealio::io
