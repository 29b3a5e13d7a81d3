#include "lio/sensor_inference.h"

#include <cmath>
#include <cstdio>
#include <tuple>

#include "io/bag_reader.h"
#include "lio/yaml_reader.h"

namespace ealio::lio {
namespace {

constexpr double kUnitTolerance = 0.25;     // relative, around 1 g
constexpr double kShareBehindMid360 = 0.1;  // of a scan's points behind the sensor

std::string Hz(double rate) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f Hz", rate);
  return text;
}

std::string Namespace(const std::string& topic) {
  const size_t slash = topic.rfind('/');
  return slash == std::string::npos || slash == 0 ? "" : topic.substr(0, slash);
}

std::vector<const io::ProbedTopic*> Candidates(const io::BagProbe& probe, bool lidar) {
  std::vector<const io::ProbedTopic*> out;
  for (const io::ProbedTopic& t : probe.topics) {
    if ((lidar ? t.lidar : t.imu) && t.count > 0) out.push_back(&t);
  }
  return out;
}

std::string List(const std::vector<const io::ProbedTopic*>& topics, const io::ProbedTopic* but) {
  std::string s;
  for (const io::ProbedTopic* t : topics) {
    if (t != but) s += (s.empty() ? "" : ", ") + t->topic + " " + Hz(t->rate);
  }
  return s;
}

std::string AllTopics(const io::BagProbe& probe) {
  std::string s;
  for (const io::ProbedTopic& t : probe.topics) {
    s += (s.empty() ? "" : ", ") + t.topic + " (" + t.type + ")";
  }
  return s.empty() ? "none" : s;
}

std::string Window(const io::BagProbe& probe) {
  char text[48];
  std::snprintf(text, sizeof(text), "first %g s", probe.seconds);
  return text;
}

// The topic the caller asked for, checked to be a candidate.
TopicChoice Wanted(const io::BagProbe& probe, const std::vector<const io::ProbedTopic*>& all,
                   const std::string& wanted, const char* what) {
  for (const io::ProbedTopic* t : all) {
    if (t->topic == wanted) return {t, "chosen on the command line"};
  }
  throw ConfigError("bag '" + probe.path + "': " + wanted + " is not a" + what +
                    " topic with messages in its " + Window(probe) +
                    "; its topics: " + AllTopics(probe));
}

std::string Alternatives(const std::vector<const io::ProbedTopic*>& all,
                         const io::ProbedTopic* chosen, const char* flag) {
  if (all.size() < 2) return "";
  return "; also " + List(all, chosen) + "; " + flag + " chooses";
}

}  // namespace

TopicChoice ChooseLidar(const io::BagProbe& probe, const std::string& wanted) {
  const auto all = Candidates(probe, true);
  if (!wanted.empty()) return Wanted(probe, all, wanted, " LiDAR");
  if (all.empty()) {
    throw ConfigError("bag '" + probe.path + "' has no LiDAR topic (livox_ros_driver/CustomMsg, " +
                      "livox_ros_driver2/CustomMsg or sensor_msgs/PointCloud2) with messages in " +
                      "its " + Window(probe) + "; its topics: " + AllTopics(probe));
  }
  const io::ProbedTopic* best = all.front();
  for (const io::ProbedTopic* t : all) {  // sorted by name: the first of equals stays
    if (std::make_tuple(t->count, t->livox_custom) >
        std::make_tuple(best->count, best->livox_custom)) {
      best = t;
    }
  }
  return {best, best->type + ", " + (all.size() == 1 ? "the only LiDAR topic" : "the most scans") +
                    ", " + Hz(best->rate) + Alternatives(all, best, "--lidar_topic")};
}

bool IsBuiltInImu(const io::ProbedTopic& lidar, const io::ProbedTopic& imu) {
  const bool livox = lidar.livox_custom || lidar.livox_fields;
  return livox && !Namespace(lidar.topic).empty() && Namespace(lidar.topic) == Namespace(imu.topic);
}

bool HasImu(const io::BagProbe& probe) { return !Candidates(probe, false).empty(); }

TopicChoice ChooseImu(const io::BagProbe& probe, const std::string& lidar_topic,
                      const std::string& wanted) {
  const auto all = Candidates(probe, false);
  if (!wanted.empty()) return Wanted(probe, all, wanted, "n IMU");
  if (all.empty()) {
    throw ConfigError(
        "bag '" + probe.path + "' has no sensor_msgs/Imu topic with messages in its " +
        Window(probe) +
        ": a run without an IMU needs `input.imu_topic: none` in a config (the LiDAR-only "
        "mode); its topics: " +
        AllTopics(probe));
  }
  const std::string ns = Namespace(lidar_topic);
  auto rank = [&](const io::ProbedTopic* t) {
    return std::make_tuple(!ns.empty() && Namespace(t->topic) == ns, t->rate, t->count);
  };
  const io::ProbedTopic* best = all.front();
  for (const io::ProbedTopic* t : all) {
    if (rank(t) > rank(best)) best = t;
  }
  const bool beside = !ns.empty() && Namespace(best->topic) == ns;
  const std::string reason = all.size() == 1 ? "the only IMU topic"
                             : beside        ? "in the LiDAR's namespace " + ns
                                             : "the highest rate";
  return {best, reason + ", " + Hz(best->rate) + Alternatives(all, best, "--imu_topic")};
}

LidarKind KindOf(const io::ProbedTopic& lidar) {
  if (!lidar.livox_custom && !lidar.livox_fields) return LidarKind::kSpinning;
  return lidar.share_behind > kShareBehindMid360 ? LidarKind::kMid360 : LidarKind::kAvia;
}

const char* KindName(LidarKind kind) {
  switch (kind) {
    case LidarKind::kAvia:
      return "Livox Avia";
    case LidarKind::kMid360:
      return "Livox Mid-360";
    case LidarKind::kSpinning:
      break;
  }
  return "spinning LiDAR";
}

UnitChoice InferAccUnit(const io::BagProbe& probe, const io::ProbedTopic& imu) {
  char norm[64];
  std::snprintf(norm, sizeof(norm), "median |a| %.3f over the first %.0f s (%llu samples)",
                imu.acc_norm, io::kStillSeconds, static_cast<unsigned long long>(imu.acc_samples));
  if (imu.acc_samples > 0 && std::abs(imu.acc_norm - 1.0) <= kUnitTolerance) {
    return {"g", std::string(norm) + ": g"};
  }
  if (imu.acc_samples > 0 &&
      std::abs(imu.acc_norm - io::kStandardGravity) <= kUnitTolerance * io::kStandardGravity) {
    return {"m/s2", std::string(norm) + ": m/s^2"};
  }
  throw ConfigError("bag '" + probe.path + "' topic " + imu.topic +
                    ": cannot tell the accelerometer's unit, " +
                    (imu.acc_samples == 0 ? std::string("no sample decodes")
                                          : std::string(norm) + " is near neither 1 (g) nor " +
                                                "9.81 (m/s^2); is the start still?") +
                    " Set input.imu_acc_unit in a config");
}

std::optional<Eigen::Isometry3d> ExtrinsicFromTf(const io::BagProbe& probe,
                                                 const io::ProbedTopic& lidar,
                                                 const io::ProbedTopic& imu, std::string* why,
                                                 std::string* warning) {
  const std::string& from = imu.frame_id;
  const std::string& to = lidar.frame_id;
  if (from.empty() || to.empty()) {
    *why = "the LiDAR or IMU messages have no frame_id";
    return std::nullopt;
  }
  // A driver that stamps its IMU with the LiDAR's frame (livox_ros_driver does) says nothing
  // of the offset between them.
  if (io::FrameName(from) == io::FrameName(to)) {
    *why = "the LiDAR and IMU messages share frame_id '" + from + "'";
    return std::nullopt;
  }
  std::vector<io::FrameTransform> both = probe.tf_static;
  both.insert(both.end(), probe.tf.begin(), probe.tf.end());
  if (auto T = io::ChainTransforms(probe.tf_static, from, to)) {
    *why = "/tf_static, " + from + " -> " + to;
    return T;
  }
  if (auto T = io::ChainTransforms(both, from, to)) {
    *why = "/tf_static and /tf, " + from + " -> " + to;
    return T;
  }
  *why = both.empty() ? "the bag has no /tf_static or /tf"
                      : "the bag's transforms do not join '" + from + "' and '" + to + "'";
  if (!both.empty()) {
    *warning = "bag '" + probe.path + "': /tf_static and /tf hold no chain of transforms from " +
               "the IMU's frame '" + from + "' (" + imu.topic + ") to the LiDAR's frame '" + to +
               "' (" + lidar.topic + ")";
  }
  return std::nullopt;
}

}  // namespace ealio::lio
