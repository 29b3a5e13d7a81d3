// tf2_msgs/TFMessage without ROS: the transforms a bag's /tf_static and /tf carry, and the
// chain of them that relates two frames (the extrinsic between a LiDAR and an IMU).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace ealio::io {

constexpr const char* kTfStaticTopic = "/tf_static";
constexpr const char* kTfTopic = "/tf";

// One geometry_msgs/TransformStamped: the child frame's pose in the parent frame (a point
// p_child maps to T_parent_child * p_child), as tf2 reads it.
struct FrameTransform {
  std::string parent;  // header.frame_id
  std::string child;   // child_frame_id
  Eigen::Isometry3d T_parent_child = Eigen::Isometry3d::Identity();
};

// "tf2_msgs/TFMessage" and its md5sum.
const char* TfDataTypeName();
const char* TfMd5Sum();

// Throws IoError(kCorrupt) naming `what` if the bytes do not deserialize, and
// IoError(kBadMessage) for a transform with a zero or non-finite quaternion or translation.
std::vector<FrameTransform> DecodeTfMessage(std::vector<std::uint8_t>& bytes,
                                            const std::string& what);

// T_target_source through the transforms taken as an undirected tree (each edge used either
// way), by the path with the fewest edges; the first transform of an edge wins over later
// ones. nullopt when no path joins the two frames. Equal frames give the identity.
std::optional<Eigen::Isometry3d> ChainTransforms(const std::vector<FrameTransform>& transforms,
                                                 const std::string& target,
                                                 const std::string& source);

// A frame id as tf2 compares it: without the leading slash tf1 wrote ("/base_link").
std::string FrameName(const std::string& id);

// header.frame_id of a serialized message that begins with a std_msgs/Header (Imu,
// PointCloud2, CustomMsg). Throws IoError(kCorrupt) naming `what` if it is cut short.
std::string DecodeHeaderFrameId(const std::vector<std::uint8_t>& bytes, const std::string& what);

}  // namespace ealio::io
