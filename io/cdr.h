// ROS2 messages (CDR, as rosbag2 and MCAP store them) to and from the ROS1 serialization of
// the same message, for the types ealio reads and writes. A ROS2 bag is read by converting
// each message to ROS1 bytes, so that everything after the bag source (message_decode,
// livox_message) stays one code path for both.
//
// CDR facts (OMG CDR as XCDR1, the encoding of ROS2's rmw layers): a 4-byte encapsulation
// header {0x00, 0x01 = CDR little-endian, 2 option bytes} precedes the data; every primitive
// is aligned to its own size (1, 2, 4 or 8 bytes), counted from the first byte after that
// header, with zero padding; a string is a uint32 length that counts a terminating NUL, then
// the characters and the NUL; a sequence is a uint32 element count, then the elements; a
// fixed array is its elements alone; a struct is its fields in order, with no alignment of
// its own. ROS1 packs the same fields with no padding, strings without the NUL.
// The two differ in the header: ROS1's std_msgs/Header starts with a uint32 seq that ROS2
// dropped (it is written as 0), and ROS1 time is uint32 sec + uint32 nsec where
// builtin_interfaces/Time is int32 sec + uint32 nanosec (a negative ROS2 time, or a ROS1
// time past 2038, is refused rather than wrapped).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/message_decode.h"

namespace ealio::io {

// The ROS2 name of a type ("sensor_msgs/msg/Imu"; Livox: "livox_ros_driver2/msg/CustomMsg").
const char* Ros2TypeName(MessageType type);

// The type a ROS2 type name stands for; false for a type ealio does not convert. Accepts the
// ROS2 spelling ("pkg/msg/Name"); livox_ros_driver2 and livox_ros_driver CustomMsg both map
// to kLivoxCustom (their fields are the same).
bool FromRos2TypeName(const std::string& name, MessageType* type);

// The message definition in the ros2msg form that MCAP's Schema records carry: the type's
// fields, then each type it uses, after a line of 80 '=' and "MSG: pkg/Name".
std::string Ros2MessageDefinition(MessageType type);

// CDR (with its encapsulation header) to ROS1 bytes. Throws IoError(kCorrupt) naming the
// field where the bytes end, a bad string or an unsupported encapsulation (big-endian, XCDR2).
std::vector<std::uint8_t> CdrToRos1(MessageType type, const std::uint8_t* data, size_t size);

// ROS1 bytes to CDR with the little-endian encapsulation header. Throws IoError(kBadMessage)
// if the bytes do not hold the type or a time does not fit ROS2's int32 seconds.
std::vector<std::uint8_t> Ros1ToCdr(MessageType type, const std::uint8_t* data, size_t size);

}  // namespace ealio::io
