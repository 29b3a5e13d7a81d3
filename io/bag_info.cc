#include "io/bag_info.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include "io/bag_source.h"
#include "io/io_error.h"
#include "io/message_decode.h"
#include "io/ros2_source.h"

namespace ealio::io {
namespace {

void AddScan(const LidarScan& scan, bool has_time, TopicInfo* t) {
  const std::uint64_t n = scan.points.size();
  const double span = scan.time_end - scan.time_begin;
  const bool first = t->points_max == 0 && t->points_min == 0 && t->points_mean == 0.0;
  t->points_min = first ? n : std::min(t->points_min, n);
  t->points_max = std::max(t->points_max, n);
  t->span_min = first ? span : std::min(t->span_min, span);
  t->span_max = std::max(t->span_max, span);
  t->points_mean += static_cast<double>(n);  // a sum until the end of the pass
  if (!has_time) ++t->scans_without_point_time;
}

const char* TypeName(FieldType type) {
  switch (type) {
    case FieldType::kInt8:
      return "int8";
    case FieldType::kUint8:
      return "uint8";
    case FieldType::kInt16:
      return "int16";
    case FieldType::kUint16:
      return "uint16";
    case FieldType::kInt32:
      return "int32";
    case FieldType::kUint32:
      return "uint32";
    case FieldType::kFloat32:
      return "float32";
    case FieldType::kFloat64:
      return "float64";
  }
  return "unknown";
}

std::string FieldList(const RawCloud& cloud) {
  std::string out;
  for (const CloudField& f : cloud.fields) {
    out += (out.empty() ? "" : " ") + f.name + ":" + TypeName(f.type);
    if (f.count != 1) out += "x" + std::to_string(f.count);
  }
  return out;
}

// The input.point_time value whose field `auto` read (CloudDecodeStats::time_field).
std::string AutoPointTime(const std::string& field) {
  if (field.empty()) return "none";
  for (TimeConvention c : AllTimeConventions()) {
    if (field == TimeConventionField(c)) {
      return std::string(TimeConventionName(c)) + " (" + field + ")";
    }
  }
  return field;
}

std::uint64_t SizeOnDisk(const std::string& path) {
  std::vector<std::string> files = Ros2StorageFiles(path);
  if (files.empty()) files.push_back(path);
  std::uint64_t size = 0;
  std::error_code ec;
  for (const std::string& f : files) {
    const auto n = std::filesystem::file_size(f, ec);
    if (!ec) size += n;
  }
  return size;
}

}  // namespace

BagInfo ReadBagInfo(const std::string& path) {
  BagInfo info;
  info.path = path;
  auto source = OpenBagSource(path, {}, SourceWindow{});
  info.indexed = source->indexed();
  info.format = source->format();
  std::map<std::string, TopicInfo> topics;
  SourceMessage msg;
  while (source->Next(&msg)) {
    const double t = static_cast<double>(msg.time_ns) * 1e-9;
    TopicInfo& ti = topics[msg.connection->topic];
    if (ti.count == 0) {
      ti.topic = msg.connection->topic;
      ti.type =
          msg.connection->stored_type.empty() ? msg.connection->type : msg.connection->stored_type;
      ti.serialization = msg.connection->serialization;
      ti.first = t;
    }
    ++ti.count;
    ti.last = std::max(ti.last, t);
    info.begin = info.messages == 0 ? t : std::min(info.begin, t);
    info.end = std::max(info.end, t);
    ++info.messages;
    const std::string what = "bag '" + path + "' topic " + ti.topic;
    std::uint64_t dropped = 0;
    const std::string& type = msg.connection->type;
    const bool livox = CarriesType(MessageType::kLivoxCustom, type, msg.connection->md5sum);
    const bool lidar = livox || type == DataTypeName(MessageType::kPointCloud2);
    if (lidar && !msg.error.empty()) throw IoError(IoErrorCode::kCorrupt, what + ": " + msg.error);
    if (livox) {
      ti.lidar = true;
      AddScan(DecodeLivoxCloud(DecodeLivox(msg.data, what), what, &dropped), true, &ti);
    } else if (type == DataTypeName(MessageType::kPointCloud2)) {
      ti.lidar = true;
      CloudDecodeStats stats;
      const RawCloud cloud = DecodePointCloud2(msg.data, what);
      const LidarScan scan = DecodeCloud(cloud, {}, what, &stats);
      if (ti.count == 1) {
        ti.fields = FieldList(cloud);
        ti.auto_point_time = AutoPointTime(stats.time_field);
      }
      AddScan(scan, stats.has_point_time, &ti);
    }
  }
  for (auto& [name, ti] : topics) {
    if (ti.lidar) ti.points_mean /= static_cast<double>(ti.count);
    info.topics.push_back(ti);
  }
  info.size_bytes = SizeOnDisk(path);
  return info;
}

}  // namespace ealio::io
