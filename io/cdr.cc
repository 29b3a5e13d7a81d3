#include "io/cdr.h"

#include <cstring>
#include <limits>

#include "io/io_error.h"

namespace ealio::io {
namespace {

// The layouts, as the .msg files define them; one table drives both directions and the
// ros2msg definitions.
enum class Prim {
  kBool,
  kUint8,
  kInt32,
  kUint32,
  kUint64,
  kFloat32,
  kFloat64,
  kString,
  kTime,
  kStruct
};
constexpr int kSequence = -1;

struct Struct;
struct Field {
  const char* name;
  Prim prim;
  int count = 1;                 // > 1: fixed array; kSequence: uint32 count, then the elements
  const Struct* type = nullptr;  // kStruct and kTime: the layout, for the definition text
  bool ros1_only = false;        // std_msgs/Header's seq
};
struct Struct {
  const char* name;  // ROS2 spelling, "pkg/msg/Name"
  std::vector<Field> fields;
};

const Struct& Time() {
  static const Struct s{"builtin_interfaces/msg/Time",
                        {{"sec", Prim::kInt32}, {"nanosec", Prim::kUint32}}};
  return s;
}
const Struct& Header() {
  static const Struct s{"std_msgs/msg/Header",
                        {{"seq", Prim::kUint32, 1, nullptr, true},
                         {"stamp", Prim::kTime, 1, &Time()},
                         {"frame_id", Prim::kString}}};
  return s;
}
const Struct& Xyz(const char* name) {
  static const Struct vector{"geometry_msgs/msg/Vector3",
                             {{"x", Prim::kFloat64}, {"y", Prim::kFloat64}, {"z", Prim::kFloat64}}};
  static const Struct point{"geometry_msgs/msg/Point", vector.fields};
  return std::strcmp(name, "Point") == 0 ? point : vector;
}
const Struct& Quaternion() {
  static const Struct s{
      "geometry_msgs/msg/Quaternion",
      {{"x", Prim::kFloat64}, {"y", Prim::kFloat64}, {"z", Prim::kFloat64}, {"w", Prim::kFloat64}}};
  return s;
}
const Struct& Pose() {
  static const Struct s{"geometry_msgs/msg/Pose",
                        {{"position", Prim::kStruct, 1, &Xyz("Point")},
                         {"orientation", Prim::kStruct, 1, &Quaternion()}}};
  return s;
}
const Struct& PoseStamped() {
  static const Struct s{
      "geometry_msgs/msg/PoseStamped",
      {{"header", Prim::kStruct, 1, &Header()}, {"pose", Prim::kStruct, 1, &Pose()}}};
  return s;
}
const Struct& Imu() {
  static const Struct s{"sensor_msgs/msg/Imu",
                        {{"header", Prim::kStruct, 1, &Header()},
                         {"orientation", Prim::kStruct, 1, &Quaternion()},
                         {"orientation_covariance", Prim::kFloat64, 9},
                         {"angular_velocity", Prim::kStruct, 1, &Xyz("Vector3")},
                         {"angular_velocity_covariance", Prim::kFloat64, 9},
                         {"linear_acceleration", Prim::kStruct, 1, &Xyz("Vector3")},
                         {"linear_acceleration_covariance", Prim::kFloat64, 9}}};
  return s;
}
const Struct& PointCloud2() {
  static const Struct field{"sensor_msgs/msg/PointField",
                            {{"name", Prim::kString},
                             {"offset", Prim::kUint32},
                             {"datatype", Prim::kUint8},
                             {"count", Prim::kUint32}}};
  static const Struct s{"sensor_msgs/msg/PointCloud2",
                        {{"header", Prim::kStruct, 1, &Header()},
                         {"height", Prim::kUint32},
                         {"width", Prim::kUint32},
                         {"fields", Prim::kStruct, kSequence, &field},
                         {"is_bigendian", Prim::kBool},
                         {"point_step", Prim::kUint32},
                         {"row_step", Prim::kUint32},
                         {"data", Prim::kUint8, kSequence},
                         {"is_dense", Prim::kBool}}};
  return s;
}
const Struct& LivoxCustom() {
  static const Struct point{"livox_ros_driver2/msg/CustomPoint",
                            {{"offset_time", Prim::kUint32},
                             {"x", Prim::kFloat32},
                             {"y", Prim::kFloat32},
                             {"z", Prim::kFloat32},
                             {"reflectivity", Prim::kUint8},
                             {"tag", Prim::kUint8},
                             {"line", Prim::kUint8}}};
  static const Struct s{"livox_ros_driver2/msg/CustomMsg",
                        {{"header", Prim::kStruct, 1, &Header()},
                         {"timebase", Prim::kUint64},
                         {"point_num", Prim::kUint32},
                         {"lidar_id", Prim::kUint8},
                         {"rsvd", Prim::kUint8, 3},
                         {"points", Prim::kStruct, kSequence, &point}}};
  return s;
}
const Struct& Odometry() {
  static const Struct twist{"geometry_msgs/msg/Twist",
                            {{"linear", Prim::kStruct, 1, &Xyz("Vector3")},
                             {"angular", Prim::kStruct, 1, &Xyz("Vector3")}}};
  static const Struct pose_cov{
      "geometry_msgs/msg/PoseWithCovariance",
      {{"pose", Prim::kStruct, 1, &Pose()}, {"covariance", Prim::kFloat64, 36}}};
  static const Struct twist_cov{
      "geometry_msgs/msg/TwistWithCovariance",
      {{"twist", Prim::kStruct, 1, &twist}, {"covariance", Prim::kFloat64, 36}}};
  static const Struct s{"nav_msgs/msg/Odometry",
                        {{"header", Prim::kStruct, 1, &Header()},
                         {"child_frame_id", Prim::kString},
                         {"pose", Prim::kStruct, 1, &pose_cov},
                         {"twist", Prim::kStruct, 1, &twist_cov}}};
  return s;
}

const Struct& Layout(MessageType type) {
  switch (type) {
    case MessageType::kImu:
      return Imu();
    case MessageType::kPointCloud2:
      return PointCloud2();
    case MessageType::kLivoxCustom:
      return LivoxCustom();
    case MessageType::kPoseStamped:
      return PoseStamped();
    case MessageType::kOdometry:
      break;
  }
  return Odometry();
}

// One side of a conversion, read. `cdr` aligns each primitive to its size from `origin`.
class In {
 public:
  In(const std::uint8_t* p, size_t n, bool cdr, const char* type)
      : p_(p), n_(n), cdr_(cdr), type_(type) {}
  template <typename T>
  T Get(const Field& f) {
    Align(sizeof(T));
    T v;
    std::memcpy(&v, Bytes(sizeof(T), f), sizeof(T));  // CDR little-endian = the host
    return v;
  }
  const std::uint8_t* Bytes(size_t n, const Field& f) {
    if (pos_ > n_ || n > n_ - pos_) {
      throw Error(std::string(cdr_ ? "CDR" : "ROS1") + " " + type_ + " message of " +
                  std::to_string(n_) + " bytes is shorter than its fields: it ends in field '" +
                  f.name + "' (needs " + std::to_string(n) + " bytes at byte " +
                  std::to_string(pos_) + ")");
    }
    pos_ += n;
    return p_ + pos_ - n;
  }
  bool cdr() const { return cdr_; }
  IoError Error(const std::string& message) const {
    return IoError(cdr_ ? IoErrorCode::kCorrupt : IoErrorCode::kBadMessage, message);
  }

 private:
  void Align(size_t a) {
    if (cdr_) pos_ = (pos_ + a - 1) / a * a;
  }
  const std::uint8_t* p_;
  size_t n_;
  size_t pos_ = 0;
  bool cdr_;
  const char* type_;
};

class Out {
 public:
  Out(bool cdr, size_t reserve) : cdr_(cdr) {
    b_.reserve(reserve + 4);
    if (cdr_) b_ = {0x00, 0x01, 0x00, 0x00};  // encapsulation: CDR little-endian
  }
  template <typename T>
  void Put(T v) {
    if (cdr_) b_.resize(kOrigin + (b_.size() - kOrigin + sizeof(T) - 1) / sizeof(T) * sizeof(T));
    PutBytes(&v, sizeof(T));
  }
  void PutBytes(const void* p, size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    b_.insert(b_.end(), c, c + n);
  }
  bool cdr() const { return cdr_; }
  std::vector<std::uint8_t> Take() { return std::move(b_); }

 private:
  static constexpr size_t kOrigin = 4;  // alignment counts from the end of the header
  bool cdr_;
  std::vector<std::uint8_t> b_;
};

void Convert(const Struct& s, In& in, Out& out);

void ConvertString(const Field& f, In& in, Out& out) {
  std::uint32_t len = in.Get<std::uint32_t>(f);
  const std::uint8_t* chars = in.Bytes(len, f);
  if (in.cdr() && len > 0) {  // some writers give an empty string length 0, without the NUL
    if (chars[len - 1] != 0) throw in.Error(std::string("string '") + f.name + "' lacks its NUL");
    --len;
  }
  out.Put<std::uint32_t>(out.cdr() ? len + 1 : len);
  out.PutBytes(chars, len);
  if (out.cdr()) out.PutBytes("", 1);
}

void ConvertTime(const Field& f, In& in, Out& out) {
  const auto sec = in.Get<std::uint32_t>(f);
  const auto nsec = in.Get<std::uint32_t>(f);
  if (sec > static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max())) {
    throw in.Error(in.cdr() ? "negative time (" + std::to_string(static_cast<std::int32_t>(sec)) +
                                  " s) in field '" + f.name + "'"
                            : "time " + std::to_string(sec) + " s in field '" + f.name +
                                  "' is past ROS2's int32 seconds");
  }
  out.Put(sec);
  out.Put(nsec);
}

void ConvertOne(const Field& f, In& in, Out& out) {
  switch (f.prim) {
    case Prim::kBool:
    case Prim::kUint8:
      return out.Put(in.Get<std::uint8_t>(f));
    case Prim::kInt32:
    case Prim::kUint32:
      return out.Put(in.Get<std::uint32_t>(f));
    case Prim::kUint64:
      return out.Put(in.Get<std::uint64_t>(f));
    case Prim::kFloat32:
      return out.Put(in.Get<float>(f));
    case Prim::kFloat64:
      return out.Put(in.Get<double>(f));
    case Prim::kString:
      return ConvertString(f, in, out);
    case Prim::kTime:
      return ConvertTime(f, in, out);
    case Prim::kStruct:
      return Convert(*f.type, in, out);
  }
}

void ConvertField(const Field& f, In& in, Out& out) {
  if (f.ros1_only) {
    const std::uint32_t seq = in.cdr() ? 0 : in.Get<std::uint32_t>(f);
    if (!out.cdr()) out.Put(seq);
    return;
  }
  std::uint32_t n = f.count > 1 ? f.count : 1;
  if (f.count == kSequence) {
    n = in.Get<std::uint32_t>(f);
    out.Put(n);
  }
  if (f.count != 1 && (f.prim == Prim::kUint8 || f.prim == Prim::kBool)) {
    out.PutBytes(in.Bytes(n, f), n);  // byte arrays need no alignment: one copy
    return;
  }
  for (std::uint32_t i = 0; i < n; ++i) ConvertOne(f, in, out);
}

void Convert(const Struct& s, In& in, Out& out) {
  for (const Field& f : s.fields) ConvertField(f, in, out);
}

// "pkg/msg/Name" -> "pkg/Name", the spelling of a .msg file's field types.
std::string MsgName(const std::string& ros2) {
  const auto pos = ros2.find("/msg/");
  return pos == std::string::npos ? ros2 : ros2.substr(0, pos) + "/" + ros2.substr(pos + 5);
}

const char* PrimName(Prim p) {
  switch (p) {
    case Prim::kBool:
      return "bool";
    case Prim::kUint8:
      return "uint8";
    case Prim::kInt32:
      return "int32";
    case Prim::kUint32:
      return "uint32";
    case Prim::kUint64:
      return "uint64";
    case Prim::kFloat32:
      return "float32";
    case Prim::kFloat64:
      return "float64";
    case Prim::kString:
      return "string";
    default:
      return "";
  }
}

void Define(const Struct& s, std::string* text, std::vector<const Struct*>* uses) {
  for (const Field& f : s.fields) {
    if (f.ros1_only) continue;
    std::string type = PrimName(f.prim);
    if (f.type) {
      type = MsgName(f.type->name);
      bool known = false;
      for (const Struct* u : *uses) known = known || u == f.type;
      if (!known) uses->push_back(f.type);
    }
    if (f.count == kSequence) type += "[]";
    if (f.count > 1) type += "[" + std::to_string(f.count) + "]";
    *text += type + " " + f.name + "\n";
  }
}

}  // namespace

const char* Ros2TypeName(MessageType type) { return Layout(type).name; }

bool FromRos2TypeName(const std::string& name, MessageType* type) {
  for (MessageType t : {MessageType::kImu, MessageType::kPointCloud2, MessageType::kLivoxCustom,
                        MessageType::kPoseStamped, MessageType::kOdometry}) {
    if (name == Ros2TypeName(t)) {
      *type = t;
      return true;
    }
  }
  if (name == "livox_ros_driver/msg/CustomMsg") {
    *type = MessageType::kLivoxCustom;
    return true;
  }
  return false;
}

std::string Ros2MessageDefinition(MessageType type) {
  std::string text;
  std::vector<const Struct*> uses;
  Define(Layout(type), &text, &uses);
  for (size_t i = 0; i < uses.size(); ++i) {  // grows while the used types are defined
    text += std::string(80, '=') + "\nMSG: " + MsgName(uses[i]->name) + "\n";
    Define(*uses[i], &text, &uses);
  }
  return text;
}

std::vector<std::uint8_t> CdrToRos1(MessageType type, const std::uint8_t* data, size_t size) {
  const Struct& layout = Layout(type);
  if (size < 4) {
    throw IoError(IoErrorCode::kCorrupt, std::string("CDR ") + layout.name + " message of " +
                                             std::to_string(size) +
                                             " bytes is shorter than its encapsulation header");
  }
  if (data[0] != 0x00 || data[1] != 0x01) {
    throw IoError(IoErrorCode::kCorrupt,
                  std::string("CDR ") + layout.name + " message has encapsulation " +
                      std::to_string(data[0]) + "," + std::to_string(data[1]) +
                      "; only little-endian XCDR1 (0,1) is read");
  }
  In in(data + 4, size - 4, true, layout.name);
  Out out(false, size);
  Convert(layout, in, out);
  return out.Take();
}

std::vector<std::uint8_t> Ros1ToCdr(MessageType type, const std::uint8_t* data, size_t size) {
  const Struct& layout = Layout(type);
  In in(data, size, false, layout.name);
  Out out(true, size);
  Convert(layout, in, out);
  return out.Take();
}

}  // namespace ealio::io
