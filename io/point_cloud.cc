#include "io/point_cloud.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "io/io_error.h"

namespace ealio::io {
namespace {

// Where and how one field is read; offset < 0 means the field is absent.
struct FieldReader {
  std::int64_t offset = -1;  // a uint32 offset would not fit an int
  FieldType type = FieldType::kFloat32;
  std::string name;
  bool present() const { return offset >= 0; }
};

template <typename T>
double Load(const std::uint8_t* p, bool swap) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return static_cast<double>(v);
}

double ReadValue(const std::uint8_t* point, const FieldReader& f, bool swap) {
  const std::uint8_t* p = point + f.offset;
  switch (f.type) {
    case FieldType::kInt8:
      return Load<std::int8_t>(p, swap);
    case FieldType::kUint8:
      return Load<std::uint8_t>(p, swap);
    case FieldType::kInt16:
      return Load<std::int16_t>(p, swap);
    case FieldType::kUint16:
      return Load<std::uint16_t>(p, swap);
    case FieldType::kInt32:
      return Load<std::int32_t>(p, swap);
    case FieldType::kUint32:
      return Load<std::uint32_t>(p, swap);
    case FieldType::kFloat32:
      return Load<float>(p, swap);
    case FieldType::kFloat64:
      return Load<double>(p, swap);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

const CloudField* FindField(const RawCloud& cloud, const std::string& name) {
  for (const CloudField& f : cloud.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

FieldReader MakeReader(const RawCloud& cloud, const CloudField& f, const std::string& what) {
  const int size = FieldTypeSize(f.type);
  if (size == 0) {
    throw IoError(IoErrorCode::kBadMessage, what + ": field '" + f.name +
                                                "' has unknown datatype " +
                                                std::to_string(static_cast<int>(f.type)));
  }
  if (f.offset + static_cast<std::uint64_t>(size) > cloud.point_step) {
    throw IoError(IoErrorCode::kBadMessage,
                  what + ": field '" + f.name + "' at offset " + std::to_string(f.offset) +
                      " lies outside point_step " + std::to_string(cloud.point_step));
  }
  return FieldReader{static_cast<std::int64_t>(f.offset), f.type, f.name};
}

// The first of `names` present in the cloud, or an absent reader.
FieldReader Optional(const RawCloud& cloud, std::initializer_list<const char*> names,
                     const std::string& what) {
  for (const char* name : names) {
    if (const CloudField* f = FindField(cloud, name)) return MakeReader(cloud, *f, what);
  }
  return {};
}

struct TimeSpec {
  FieldReader reader;
  std::string name;
  double scale = 1.0;  // to seconds
  bool absolute = false;
};

bool IsFloat(FieldType t) { return t == FieldType::kFloat32 || t == FieldType::kFloat64; }
bool IsInteger(FieldType t) { return !IsFloat(t) && FieldTypeSize(t) > 0; }

// The fixed conventions: their input.point_time name, the field each reads and how.
struct TimeRule {
  TimeConvention convention;
  const char* config_name;
  const char* field;
  bool want_float;
  double scale;
  bool absolute;
};
constexpr TimeRule kTimeRules[] = {
    {TimeConvention::kVelodyne, "velodyne", "time", true, 1.0, false},
    {TimeConvention::kOuster, "ouster", "t", false, 1e-9, false},
    {TimeConvention::kHesai, "hesai", "timestamp", true, 1.0, true},
    {TimeConvention::kLivox, "livox", "offset_time", false, 1e-9, false},
};

const TimeRule* RuleOf(TimeConvention c) {
  for (const TimeRule& r : kTimeRules) {
    if (r.convention == c) return &r;
  }
  return nullptr;
}

// Resolves the per-point time field of one convention; returns false if its field is
// absent, throws if it is present with a type the convention does not define.
bool ResolveConvention(const RawCloud& cloud, TimeConvention c, const std::string& what,
                       TimeSpec* spec) {
  const TimeRule* r = RuleOf(c);
  if (r == nullptr) return false;
  const CloudField* f = FindField(cloud, r->field);
  if (!f) return false;
  const bool ok = r->want_float ? IsFloat(f->type) : IsInteger(f->type);
  if (!ok) {
    throw IoError(IoErrorCode::kBadMessage,
                  what + ": time field '" + f->name + "' has unsupported datatype " +
                      std::to_string(static_cast<int>(f->type)) + " for its convention");
  }
  // A float32 holds today's absolute time in steps of 128 s: every point would be timed
  // wrong, and the scan with them.
  if (r->absolute && f->type != FieldType::kFloat64) {
    throw IoError(IoErrorCode::kBadMessage,
                  what + ": time field '" + f->name +
                      "' holds absolute seconds and must be float64, not float32 (set "
                      "input.point_time for this driver)");
  }
  *spec = TimeSpec{MakeReader(cloud, *f, what), r->field, r->scale, r->absolute};
  return true;
}

// "x, y, z, intensity, t": the cloud's field names, for messages about a missing one.
std::string FieldNames(const RawCloud& cloud) {
  std::string names;
  for (const CloudField& f : cloud.fields) names += (names.empty() ? "" : ", ") + f.name;
  return names.empty() ? "none" : names;
}

TimeSpec ResolveTime(const RawCloud& cloud, const CloudDecodeParams& params,
                     const std::string& what) {
  TimeSpec spec;
  switch (params.time) {
    case TimeConvention::kNone:
      return spec;
    case TimeConvention::kCustom: {
      const CloudField* f = FindField(cloud, params.time_field);
      if (!f) {
        throw IoError(IoErrorCode::kBadMessage,
                      what + ": configured time field '" + params.time_field +
                          "' is absent; the cloud's fields: " + FieldNames(cloud));
      }
      return TimeSpec{MakeReader(cloud, *f, what), f->name, params.time_scale,
                      params.time_absolute};
    }
    case TimeConvention::kAuto:
      for (const TimeRule& r : kTimeRules) {  // in the table's order
        if (ResolveConvention(cloud, r.convention, what, &spec)) return spec;
      }
      return spec;
    default:
      if (!ResolveConvention(cloud, params.time, what, &spec)) {
        throw IoError(IoErrorCode::kBadMessage, what + ": input.point_time wants the field '" +
                                                    TimeConventionField(params.time) +
                                                    "', which the cloud does not have; its " +
                                                    "fields: " + FieldNames(cloud) +
                                                    " (input.point_time: auto finds any "
                                                    "known one)");
      }
      return spec;
  }
}

// A ring/line number: LidarPoint keeps one byte, and no LiDAR has more than 256 lines, so a
// value outside 0..255 (or NaN) is a broken field, not something to wrap around.
std::uint8_t ReadLine(const std::uint8_t* point, const FieldReader& f, bool swap,
                      const std::string& what) {
  const double line = ReadValue(point, f, swap);
  if (!(line >= 0.0 && line < 256.0)) {
    throw IoError(IoErrorCode::kBadMessage, what + ": field '" + f.name + "' has value " +
                                                std::to_string(line) +
                                                ", not a line number 0..255");
  }
  return static_cast<std::uint8_t>(line);
}

FieldReader Required(const RawCloud& cloud, const char* name, const std::string& what) {
  const CloudField* f = FindField(cloud, name);
  if (!f) {
    throw IoError(IoErrorCode::kBadMessage,
                  what + ": PointCloud2 has no '" + std::string(name) + "' field");
  }
  return MakeReader(cloud, *f, what);
}

void CheckSizes(const RawCloud& cloud, const std::string& what) {
  const std::uint64_t row_bytes = static_cast<std::uint64_t>(cloud.width) * cloud.point_step;
  if (cloud.height > 1 && cloud.row_step < row_bytes) {
    throw IoError(IoErrorCode::kBadMessage,
                  what + ": row_step " + std::to_string(cloud.row_step) + " < width * point_step");
  }
  const std::uint64_t stride = cloud.height > 1 ? cloud.row_step : row_bytes;
  const std::uint64_t need = cloud.height == 0 ? 0 : stride * (cloud.height - 1) + row_bytes;
  if (cloud.data.size() < need) {
    throw IoError(IoErrorCode::kBadMessage, what + ": data has " +
                                                std::to_string(cloud.data.size()) +
                                                " bytes, layout needs " + std::to_string(need));
  }
}

// A point's time this far from its header stamp is not a time in the field's unit (a
// nanosecond count read as seconds, another clock): more than half of a cloud's points so is
// a wrong convention, not damage.
constexpr double kMaxPointTimeFromStamp = 3600.0;

void CheckTimeUnit(const TimeSpec& ts, std::uint64_t implausible, std::size_t points,
                   double example, const std::string& what) {
  if (implausible * 2 <= points || implausible == 0) return;
  std::ostringstream ss;
  ss.precision(15);
  ss << what << ": time field '" << ts.name << "' gives points " << example
     << " s from the header stamp: not " << (ts.absolute ? "absolute" : "relative")
     << " seconds in this convention (nanoseconds?); set input.point_time";
  throw IoError(IoErrorCode::kBadMessage, ss.str());
}

}  // namespace

const char* TimeConventionName(TimeConvention c) {
  switch (c) {
    case TimeConvention::kAuto:
      return "auto";
    case TimeConvention::kCustom:
      return "custom";
    case TimeConvention::kNone:
      return "none";
    default:
      return RuleOf(c)->config_name;
  }
}

const char* TimeConventionField(TimeConvention c) {
  const TimeRule* r = RuleOf(c);
  return r ? r->field : "";
}

const std::vector<TimeConvention>& AllTimeConventions() {
  static const std::vector<TimeConvention> all = {
      TimeConvention::kAuto,  TimeConvention::kVelodyne, TimeConvention::kOuster,
      TimeConvention::kHesai, TimeConvention::kLivox,    TimeConvention::kCustom,
      TimeConvention::kNone};
  return all;
}

int FieldTypeSize(FieldType type) {
  switch (type) {
    case FieldType::kInt8:
    case FieldType::kUint8:
      return 1;
    case FieldType::kInt16:
    case FieldType::kUint16:
      return 2;
    case FieldType::kInt32:
    case FieldType::kUint32:
    case FieldType::kFloat32:
      return 4;
    case FieldType::kFloat64:
      return 8;
  }
  return 0;
}

LidarScan DecodeCloud(const RawCloud& cloud, const CloudDecodeParams& params,
                      const std::string& what, CloudDecodeStats* stats) {
  const FieldReader fx = Required(cloud, "x", what);
  const FieldReader fy = Required(cloud, "y", what);
  const FieldReader fz = Required(cloud, "z", what);
  const FieldReader fi = Optional(cloud, {"intensity", "reflectivity"}, what);
  const FieldReader fr = Optional(cloud, {"ring", "line"}, what);
  const TimeSpec ts = ResolveTime(cloud, params, what);
  CheckSizes(cloud, what);
  const bool swap = cloud.is_bigendian;
  const std::uint64_t stride = cloud.height > 1
                                   ? cloud.row_step
                                   : static_cast<std::uint64_t>(cloud.width) * cloud.point_step;

  LidarScan scan;
  scan.points.reserve(static_cast<size_t>(cloud.width) * cloud.height);
  CloudDecodeStats local;
  local.has_point_time = ts.reader.present();
  local.time_field = ts.name;
  double t_min = std::numeric_limits<double>::infinity();
  double t_max = -t_min;
  std::uint64_t implausible = 0;  // points timed over kMaxPointTimeFromStamp from the stamp
  double implausible_offset = 0.0;
  // A cloud of zero-width rows has no points, however many rows it claims.
  const std::uint32_t rows = cloud.width == 0 ? 0 : cloud.height;
  for (std::uint32_t row = 0; row < rows; ++row) {
    const std::uint8_t* base = cloud.data.data() + row * stride;
    for (std::uint32_t col = 0; col < cloud.width; ++col) {
      const std::uint8_t* pt = base + static_cast<std::uint64_t>(col) * cloud.point_step;
      LidarPoint p;
      p.p_lidar =
          Eigen::Vector3d(ReadValue(pt, fx, swap), ReadValue(pt, fy, swap), ReadValue(pt, fz, swap))
              .cast<float>();
      if (!p.p_lidar.allFinite()) {
        ++local.points_dropped_nonfinite;
        continue;
      }
      p.time = cloud.stamp;
      if (ts.reader.present()) {
        const double t = ReadValue(pt, ts.reader, swap) * ts.scale;
        p.time = ts.absolute ? t : cloud.stamp + t;
      }
      if (!std::isfinite(p.time)) {  // a NaN time is as unusable as a NaN coordinate
        ++local.points_dropped_nonfinite;
        continue;
      }
      if (std::abs(p.time - cloud.stamp) > kMaxPointTimeFromStamp) {
        ++implausible;
        implausible_offset = p.time - cloud.stamp;
      }
      if (fi.present()) p.intensity = static_cast<float>(ReadValue(pt, fi, swap));
      if (fr.present()) p.line = ReadLine(pt, fr, swap, what);
      t_min = std::min(t_min, p.time);
      t_max = std::max(t_max, p.time);
      scan.points.push_back(p);
    }
  }
  CheckTimeUnit(ts, implausible, scan.points.size(), implausible_offset, what);
  scan.time_begin = scan.points.empty() ? cloud.stamp : std::min(t_min, cloud.stamp);
  scan.time_end = scan.points.empty() ? cloud.stamp : std::max(t_max, scan.time_begin);
  if (ts.absolute && !scan.points.empty()) scan.time_begin = t_min;
  if (stats) *stats = local;
  return scan;
}

RawCloud EncodeVelodyneCloud(const LidarScan& scan, const std::string& frame_id) {
  RawCloud cloud;
  cloud.stamp = scan.time_begin;
  cloud.frame_id = frame_id;
  cloud.fields = {{"x", 0, FieldType::kFloat32, 1},    {"y", 4, FieldType::kFloat32, 1},
                  {"z", 8, FieldType::kFloat32, 1},    {"intensity", 12, FieldType::kFloat32, 1},
                  {"ring", 16, FieldType::kUint16, 1}, {"time", 18, FieldType::kFloat32, 1}};
  cloud.point_step = 22;
  cloud.width = static_cast<std::uint32_t>(scan.points.size());
  cloud.row_step = cloud.width * cloud.point_step;
  cloud.data.resize(cloud.row_step);
  bool dense = true;
  std::uint8_t* out = cloud.data.data();
  for (const LidarPoint& p : scan.points) {
    const float xyzi[4] = {p.p_lidar.x(), p.p_lidar.y(), p.p_lidar.z(), p.intensity};
    const std::uint16_t ring = p.line;
    const float t = static_cast<float>(p.time - scan.time_begin);
    std::memcpy(out, xyzi, sizeof(xyzi));
    std::memcpy(out + 16, &ring, sizeof(ring));
    std::memcpy(out + 18, &t, sizeof(t));
    dense = dense && p.p_lidar.allFinite();
    out += cloud.point_step;
  }
  cloud.is_dense = dense;
  return cloud;
}

}  // namespace ealio::io
