// The live node's edge: the serialized ROS1 messages of the subscribed topics, as they arrive,
// to the IMU samples and scans lio::Odometry takes. They are decoded exactly as io::BagReader
// decodes a bag (io::DecodeMessage) and judged by the same stamp checks, the receipt time
// standing in for the bag's record time, so a bag played into the node gives the trajectory
// ealio_run gives on the bag. ROS-free: the node hands over bytes and the connection's type.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "io/bag_reader.h"
#include "io/stamp_check.h"

namespace ealio::ros1 {

class LiveInput {
 public:
  // params.lidar_topic and params.imu_topic name the topics as subscribed (after remapping);
  // the other fields decode them as in a bag.
  explicit LiveInput(const io::BagReaderParams& params);

  // The message `bytes` of `topic`, whose connection says `datatype` and `md5sum`, received at
  // `receipt` (s). False when it is not to be used, with a warning: a topic not configured, a
  // type other than the configured one (warned once per topic), bytes that do not decode, or
  // a stamp off the topic's clock. Never throws for bad input.
  bool Convert(const std::string& topic, const std::string& datatype, const std::string& md5sum,
               double receipt, std::vector<std::uint8_t>* bytes, io::BagMessage* msg);

  // What went wrong since the last call, oldest first.
  std::vector<std::string> TakeWarnings();
  const io::BagStats& stats() const { return stats_; }

 private:
  bool TypeMatches(const std::string& topic, io::MessageType want, const std::string& datatype,
                   const std::string& md5sum);
  bool Admit(io::BagMessage* msg, const std::string& what);
  // A finding about one message: listed up to a limit per kind, then only counted.
  void WarnListed(const std::string& kind, const std::string& warning);

  io::BagReaderParams params_;
  std::map<std::string, io::MessageType> expected_;  // topic -> configured type
  std::map<std::string, bool> wrong_type_;           // topics warned of a wrong type
  std::map<std::string, int> listed_;                // kind of finding -> how many so far
  io::StampGate gate_;
  io::BagStats stats_;
  std::vector<std::string> warnings_;
};

}  // namespace ealio::ros1
