// Stamps judged against their neighbours, so that one bad stamp costs one message: a point
// timed far from the rest of its scan is dropped from the scan, and a message whose stamp
// disagrees with its topic's clock (measured against the bag's record times) is dropped
// alone. Without this, one scan stamped in the far future makes every later scan look as if
// its time went back, and all of them are lost.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "core/types.h"

namespace ealio::io {

// Seconds a point may lie from its scan's median point time: a scan lasts 0.1-0.2 s, so a
// point a second away is a damaged time field, not a slow scanner.
constexpr double kMaxPointTimeFromMedian = 1.0;

// Drops the points of `scan` timed more than kMaxPointTimeFromMedian from its median point
// time and narrows time_begin / time_end to the points kept. Returns how many were dropped.
std::uint64_t DropPointTimeOutliers(LidarScan* scan);

// Per topic, the offset of the message stamps from the bag's record times. A message whose
// offset leaves the topic's by more than `tolerance` is an outlier and dropped (2 s: above
// the jitter of a recorder's queue, below a gap the odometry would restart across); when
// `confirmations` messages in a row agree on a new offset, the topic's clock really jumped
// and the new offset is followed from the next message on; unless the jump is over
// `max_followed_jump` (a day's jump of a clock that lost its sync), which no estimator can
// bridge: extrapolating the motion across it would put the trajectory kilometres away.
class StampGate {
 public:
  explicit StampGate(double tolerance = 2.0, int confirmations = 5,
                     double max_followed_jump = 3600.0)
      : tolerance_(tolerance),
        confirmations_(confirmations),
        max_followed_jump_(max_followed_jump) {}

  // kClockBroken: the confirmed jump is too large to follow.
  enum class Verdict { kAccept, kDrop, kClockJumped, kClockBroken };
  // `stamp` is the message's own time (header stamp, scan end), `record` the bag's.
  Verdict Judge(const std::string& topic, double stamp, double record);
  // The offset jump of the last kDrop or kClockJumped verdict, seconds.
  double last_jump() const { return last_jump_; }

 private:
  struct TopicClock {
    double offset = 0.0;               // stamp - record, followed as it drifts
    std::optional<double> new_offset;  // the offset the outliers in a row agree on
    int agreeing = 0;                  // how many in a row
  };
  double tolerance_;
  int confirmations_;
  double max_followed_jump_;
  std::map<std::string, TopicClock> clocks_;
  double last_jump_ = 0.0;
};

}  // namespace ealio::io
