#include "io/stamp_check.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ealio::io {

std::uint64_t DropPointTimeOutliers(LidarScan* scan) {
  if (scan->points.empty()) return 0;
  std::vector<double> times;
  times.reserve(scan->points.size());
  for (const LidarPoint& p : scan->points) times.push_back(p.time);
  const auto mid = times.begin() + times.size() / 2;
  std::nth_element(times.begin(), mid, times.end());
  const double median = *mid;
  auto outlier = [median](const LidarPoint& p) {
    return !(std::abs(p.time - median) <= kMaxPointTimeFromMedian);
  };
  const auto kept_end = std::remove_if(scan->points.begin(), scan->points.end(), outlier);
  const std::uint64_t dropped = static_cast<std::uint64_t>(scan->points.end() - kept_end);
  if (dropped == 0) return 0;  // a sound scan keeps its times exactly as decoded
  scan->points.erase(kept_end, scan->points.end());
  double t_min = median, t_max = median;
  for (const LidarPoint& p : scan->points) {
    t_min = std::min(t_min, p.time);
    t_max = std::max(t_max, p.time);
  }
  // The header's time stays the beginning if it is near the points (Livox: the timebase).
  if (!(std::abs(scan->time_begin - median) <= kMaxPointTimeFromMedian)) scan->time_begin = t_min;
  scan->time_begin = std::min(scan->time_begin, t_min);
  scan->time_end = std::max(t_max, scan->time_begin);
  return dropped;
}

StampGate::Verdict StampGate::Judge(const std::string& topic, double stamp, double record) {
  const double offset = stamp - record;
  if (!std::isfinite(offset)) return Verdict::kAccept;  // the odometry drops it, warned
  auto [it, first] = clocks_.try_emplace(topic);
  TopicClock& clock = it->second;
  if (first) {
    clock.offset = offset;
    return Verdict::kAccept;
  }
  if (std::abs(offset - clock.offset) <= tolerance_) {
    clock.offset = offset;
    clock.new_offset.reset();
    clock.agreeing = 0;
    return Verdict::kAccept;
  }
  last_jump_ = offset - clock.offset;
  if (clock.new_offset && std::abs(offset - *clock.new_offset) <= tolerance_) {
    ++clock.agreeing;
  } else {
    clock.agreeing = 1;
  }
  clock.new_offset = offset;
  if (clock.agreeing < confirmations_) return Verdict::kDrop;
  if (std::abs(offset - clock.offset) > max_followed_jump_) return Verdict::kClockBroken;
  clock.offset = offset;
  clock.new_offset.reset();
  clock.agreeing = 0;
  return Verdict::kClockJumped;
}

}  // namespace ealio::io
