// Serialized ROS messages (as stored in a bag) to ealio types. The interface is ROS-free;
// the implementation uses Debian's message headers and roscpp_serialization.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/types.h"
#include "io/livox_message.h"
#include "io/point_cloud.h"

namespace ealio::io {

enum class MessageType { kImu, kPointCloud2, kLivoxCustom, kPoseStamped, kOdometry };

// ROS datatype name ("sensor_msgs/Imu") and md5sum of a supported type.
const char* DataTypeName(MessageType type);
const char* Md5Sum(MessageType type);
// Whether a connection of `datatype` and `md5sum` carries `type`: its own name, or for
// kLivoxCustom also livox_ros_driver2/CustomMsg, whose definition (and md5sum) is v1's.
bool CarriesType(MessageType type, const std::string& datatype, const std::string& md5sum);

// Each throws IoError(kCorrupt) naming `what` if the bytes do not deserialize (too short,
// or an array longer than the message).
ImuSample DecodeImu(std::vector<std::uint8_t>& bytes, double acc_scale, const std::string& what);
StampedPose DecodePose(std::vector<std::uint8_t>& bytes, const std::string& what);
RawCloud DecodePointCloud2(std::vector<std::uint8_t>& bytes, const std::string& what);
LivoxCloud DecodeLivox(std::vector<std::uint8_t>& bytes, const std::string& what);

}  // namespace ealio::io
