#include "ros/live_input.h"

#include <sstream>
#include <utility>

#include "io/io_error.h"
#include "io/message_decode.h"

namespace ealio::ros1 {
namespace {

// Findings of one kind listed one by one before they are only counted, as the bag reader does.
constexpr int kMaxListedWarnings = 20;

std::string Where(const std::string& topic, double receipt) {
  std::ostringstream ss;
  ss.precision(15);
  ss << "topic " << topic << " received at t=" << receipt;
  return ss.str();
}

}  // namespace

LiveInput::LiveInput(const io::BagReaderParams& params) : params_(params) {
  if (!params.lidar_topic.empty()) {
    expected_[params.lidar_topic] = io::LidarMessageType(params.lidar_format);
  }
  if (!params.imu_topic.empty()) expected_[params.imu_topic] = io::MessageType::kImu;
}

bool LiveInput::Convert(const std::string& topic, const std::string& datatype,
                        const std::string& md5sum, double receipt, std::vector<std::uint8_t>* bytes,
                        io::BagMessage* msg) {
  const auto it = expected_.find(topic);
  if (it == expected_.end()) {
    WarnListed("messages of other topics", Where(topic, receipt) + ": not a configured topic");
    return false;
  }
  if (!TypeMatches(topic, it->second, datatype, md5sum)) return false;
  msg->topic = topic;
  msg->stamp = receipt;
  const std::string what = Where(topic, receipt);
  try {
    io::DecodeMessage(it->second, params_, what, bytes, msg, &stats_);
  } catch (const io::IoError& e) {
    ++stats_.messages_skipped;
    WarnListed("undecodable messages", std::string(e.what()) + "; message skipped");
    return false;
  }
  if (!Admit(msg, what)) return false;
  if (msg->kind == io::BagMessageKind::kImu) ++stats_.imu;
  if (msg->kind == io::BagMessageKind::kLidar) {
    ++stats_.scans;
    stats_.points += msg->scan.points.size();
  }
  return true;
}

bool LiveInput::TypeMatches(const std::string& topic, io::MessageType want,
                            const std::string& datatype, const std::string& md5sum) {
  if (io::CarriesType(want, datatype, md5sum)) return true;  // livox_ros_driver2 too
  if (!wrong_type_[topic]) {
    warnings_.push_back("topic " + topic + " has type " + datatype + " (md5 " + md5sum +
                        "), expected " + io::DataTypeName(want) + "; its messages are ignored");
    wrong_type_[topic] = true;
  }
  ++stats_.messages_skipped;
  return false;
}

// As io::BagReader judges a message: points timed far from their scan are dropped, and a
// message whose stamp leaves its topic's clock is dropped alone.
bool LiveInput::Admit(io::BagMessage* msg, const std::string& what) {
  double stamp = msg->imu.time;
  if (msg->kind == io::BagMessageKind::kLidar) {
    const std::uint64_t dropped = io::DropPointTimeOutliers(&msg->scan);
    if (dropped > 0) {
      stats_.points_dropped_time += dropped;
      WarnListed("point-time findings",
                 what + ": " + std::to_string(dropped) +
                     " points timed over 1 s from the scan's median point time dropped");
    }
    stamp = msg->scan.time_end;
  }
  const io::StampGate::Verdict verdict = gate_.Judge(msg->topic, stamp, msg->stamp);
  if (verdict == io::StampGate::Verdict::kAccept) return true;
  std::ostringstream ss;
  ss.precision(15);
  ss << what << ": stamp " << stamp << " is " << gate_.last_jump()
     << " s off the topic's clock (judged against the receipt times of its neighbours)";
  if (verdict == io::StampGate::Verdict::kClockJumped) {
    warnings_.push_back(ss.str() + "; the messages after it agree, so the clock jumped: followed");
    return true;
  }
  ++stats_.stamps_dropped;
  WarnListed("outlier stamps", ss.str() + "; message dropped");
  return false;
}

void LiveInput::WarnListed(const std::string& kind, const std::string& warning) {
  int& n = listed_[kind];
  if (n < kMaxListedWarnings) warnings_.push_back(warning);
  if (n == kMaxListedWarnings) warnings_.push_back("further " + kind + " are not listed");
  ++n;
}

std::vector<std::string> LiveInput::TakeWarnings() { return std::exchange(warnings_, {}); }

}  // namespace ealio::ros1
