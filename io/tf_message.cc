#include "io/tf_message.h"

#include <cmath>
#include <cstring>
#include <deque>
#include <map>
#include <set>

#include <ros/serialization.h>
#include <tf2_msgs/TFMessage.h>

#include "io/io_error.h"

namespace ealio::io {
namespace {

FrameTransform FromRos(const geometry_msgs::TransformStamped& m, const std::string& what) {
  const auto& t = m.transform.translation;
  const auto& r = m.transform.rotation;
  const Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  const Eigen::Vector3d p(t.x, t.y, t.z);
  if (!p.allFinite() || !q.coeffs().allFinite() || !(q.norm() > 1e-6)) {
    throw IoError(IoErrorCode::kBadMessage, what + ": transform " + m.header.frame_id + " -> " +
                                                m.child_frame_id +
                                                " has a non-finite value or a zero quaternion");
  }
  FrameTransform f;
  f.parent = m.header.frame_id;
  f.child = m.child_frame_id;
  f.T_parent_child.linear() = q.normalized().toRotationMatrix();
  f.T_parent_child.translation() = p;
  return f;
}

}  // namespace

std::string FrameName(const std::string& id) {
  return !id.empty() && id[0] == '/' ? id.substr(1) : id;
}

const char* TfDataTypeName() { return ros::message_traits::DataType<tf2_msgs::TFMessage>::value(); }
const char* TfMd5Sum() { return ros::message_traits::MD5Sum<tf2_msgs::TFMessage>::value(); }

std::vector<FrameTransform> DecodeTfMessage(std::vector<std::uint8_t>& bytes,
                                            const std::string& what) {
  // Each TransformStamped is at least a header (4 + 8 + 4), a child id (4) and 7 doubles:
  // a count past what the bytes can hold is damage, not a huge allocation to attempt.
  if (bytes.size() < 4) throw IoError(IoErrorCode::kCorrupt, what + ": TFMessage is cut short");
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data(), 4);
  if (static_cast<std::uint64_t>(count) * 76 > bytes.size() - 4) {
    throw IoError(IoErrorCode::kCorrupt, what + ": TFMessage is shorter than its content");
  }
  tf2_msgs::TFMessage msg;
  try {
    ros::serialization::IStream s(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
    ros::serialization::deserialize(s, msg);
  } catch (const std::exception& e) {
    throw IoError(IoErrorCode::kCorrupt, what + ": TFMessage does not deserialize: " + e.what());
  }
  std::vector<FrameTransform> out;
  for (const auto& m : msg.transforms) out.push_back(FromRos(m, what));
  return out;
}

std::optional<Eigen::Isometry3d> ChainTransforms(const std::vector<FrameTransform>& transforms,
                                                 const std::string& target,
                                                 const std::string& source) {
  // Edges both ways: from[a][b] = T_a_b. std::map keeps the search order, and so the chosen
  // path, independent of the order the bag listed the frames in.
  std::map<std::string, std::map<std::string, Eigen::Isometry3d>> from;
  for (const FrameTransform& f : transforms) {
    const std::string parent = FrameName(f.parent), child = FrameName(f.child);
    if (parent == child || from[parent].count(child)) continue;
    from[parent].emplace(child, f.T_parent_child);
    from[child].emplace(parent, f.T_parent_child.inverse());
  }
  // Breadth first from the target: T_target_frame for every frame reached.
  std::map<std::string, Eigen::Isometry3d> reached{
      {FrameName(target), Eigen::Isometry3d::Identity()}};
  std::deque<std::string> queue{FrameName(target)};
  while (!queue.empty()) {
    const std::string frame = queue.front();
    queue.pop_front();
    if (frame == FrameName(source)) return reached.at(frame);
    for (const auto& [next, T_frame_next] : from[frame]) {
      if (reached.count(next)) continue;
      reached.emplace(next, reached.at(frame) * T_frame_next);
      queue.push_back(next);
    }
  }
  return std::nullopt;
}

std::string DecodeHeaderFrameId(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  constexpr size_t kIdAt = 4 + 8;  // seq, stamp
  std::uint32_t length = 0;
  if (bytes.size() >= kIdAt + 4) std::memcpy(&length, bytes.data() + kIdAt, 4);
  if (bytes.size() < kIdAt + 4 || length > bytes.size() - kIdAt - 4) {
    throw IoError(IoErrorCode::kCorrupt, what + ": message is shorter than its header");
  }
  return std::string(reinterpret_cast<const char*>(bytes.data()) + kIdAt + 4, length);
}

}  // namespace ealio::io
