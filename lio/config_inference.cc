#include "lio/config_inference.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

#include "io/bag_probe.h"
#include "lio/config_writer.h"
#include "lio/sensor_inference.h"

namespace ealio::lio {
namespace {

constexpr const char* kTranslation = "extrinsics.imu_lidar.translation";
constexpr const char* kRotation = "extrinsics.imu_lidar.rotation";

// The keys of an IMU's own figures, taken from velodyne.yaml for an IMU that is no Livox
// LiDAR's built-in one.
const std::vector<std::string>& ImuNoiseKeys() {
  static const std::vector<std::string> keys = {
      "imu.acc_noise", "imu.gyro_noise", "imu.acc_bias_walk", "imu.gyro_bias_walk",
      "imu.max_gap",   "imu.acc_range",  "imu.gyro_range"};
  return keys;
}

// The file being assembled: every key, each with its text and where it came from.
class Assembly {
 public:
  explicit Assembly(const std::vector<ConfigEntry>& defaults) : entries_(defaults) {}

  void Set(const std::string& key, const std::string& value, const std::string& comment) {
    ConfigEntry* e = Find(key);
    if (e == nullptr) throw ConfigError("unknown configuration key '" + key + "'");
    e->value = value;
    e->comment = comment;
  }
  // The keys of a file, as written there.
  void SetFrom(const std::string& path, const std::string& comment,
               const std::vector<std::string>& only = {}) {
    for (const auto& [key, value] : YamlReader(path).LeafTexts()) {
      if (only.empty() || std::count(only.begin(), only.end(), key)) Set(key, value, comment);
    }
  }
  std::string Value(const std::string& key) const { return Find(key)->value; }
  const std::vector<ConfigEntry>& entries() const { return entries_; }

 private:
  ConfigEntry* Find(const std::string& key) const {
    for (const ConfigEntry& e : entries_) {
      if (e.key == key) return const_cast<ConfigEntry*>(&e);
    }
    return nullptr;
  }
  std::vector<ConfigEntry> entries_;
};

std::vector<ConfigEntry> DefaultEntries() {
  const Config defaults;
  return ConfigEntries(defaults);
}

std::string TemplateFile(LidarKind kind) {
  return kind == LidarKind::kAvia     ? "avia.yaml"
         : kind == LidarKind::kMid360 ? "mid360.yaml"
                                      : "velodyne.yaml";
}

struct Inference {
  Assembly* file;
  ResolvedConfig* out;
  void Add(const std::string& key, const std::string& value, const std::string& why) {
    file->Set(key, value, "inferred: " + why);
    out->inferred.push_back({key, value, why});
  }
};

// The keys a user's config leaves out (or all of them without one) that the bag can tell.
std::set<std::string> Missing(const InferenceRequest& request) {
  std::set<std::string> missing(InferableKeys().begin(), InferableKeys().end());
  if (!request.config.empty()) {
    for (const auto& [key, value] : YamlReader(request.config).LeafTexts()) missing.erase(key);
  }
  if (!request.lidar_topic.empty()) missing.erase("input.lidar_topic");
  if (!request.imu_topic.empty()) missing.erase("input.imu_topic");
  // The extrinsic is one value: a file that gives half of it gives a wrong one.
  if (missing.count(kTranslation) != missing.count(kRotation)) {
    throw ConfigError(request.config + ": give both " + std::string(kTranslation) + " and " +
                      kRotation + ", or neither (to read them from the bag)");
  }
  return missing;
}

std::string Unquoted(const std::string& yaml_text) {
  if (yaml_text.size() >= 2 && yaml_text.front() == '"') {
    return yaml_text.substr(1, yaml_text.size() - 2);
  }
  return yaml_text;
}

const io::ProbedTopic& Topic(const io::BagProbe& probe, const std::string& name, const char* what) {
  for (const io::ProbedTopic& t : probe.topics) {
    if (t.topic == name) return t;
  }
  throw ConfigError("bag '" + probe.path + "' has no " + what + " topic " + name);
}

void InferExtrinsic(const io::BagProbe& probe, const io::ProbedTopic& lidar,
                    const io::ProbedTopic& imu, const std::string& config_dir, Inference* inf) {
  std::string why, warning;
  if (auto T = ExtrinsicFromTf(probe, lidar, imu, &why, &warning)) {
    Config c;
    c.odometry.T_imu_lidar = *T;
    for (const ConfigEntry& e : ConfigEntries(c)) {
      if (e.key == kTranslation || e.key == kRotation) inf->Add(e.key, e.value, why);
    }
    return;
  }
  if (!warning.empty()) inf->out->warnings.push_back(warning);
  const std::string file = TemplateFile(KindOf(lidar));
  if (IsBuiltInImu(lidar, imu) && std::filesystem::is_regular_file(config_dir + "/" + file)) {
    Assembly shipped(DefaultEntries());
    shipped.SetFrom(config_dir + "/" + file, "");
    const std::string reason = why + "; the " + KindName(KindOf(lidar)) +
                               "'s built-in IMU: the factory extrinsic of config/" + file;
    inf->Add(kTranslation, shipped.Value(kTranslation), reason);
    inf->Add(kRotation, shipped.Value(kRotation), reason);
    return;
  }
  inf->Add(kTranslation, "[0, 0, 0]", why + "; IDENTITY ASSUMED");
  inf->Add(kRotation, "[0, 0, 0, 1]", why + "; IDENTITY ASSUMED");
  inf->out->warnings.push_back(
      "no extrinsic between " + lidar.topic + " and " + imu.topic + " (" + why +
      "): T_imu_lidar is taken as the IDENTITY; a LiDAR mounted away from its IMU will give a "
      "wrong trajectory. Set extrinsics.imu_lidar in a config (start from config_used.yaml)");
}

// Without a config: the shipped config of the sensor, the external-IMU figures where the
// IMU is not the LiDAR's own.
// `imu` null: the LiDAR alone.
void UseShippedConfig(const io::ProbedTopic& lidar, const io::ProbedTopic* imu,
                      const std::string& dir, Assembly* file, ResolvedConfig* out) {
  const LidarKind kind = KindOf(lidar);
  const std::string base = TemplateFile(kind);
  if (!std::filesystem::is_regular_file(dir + "/" + base)) {
    out->base = "the reader's defaults";
    out->warnings.push_back("the shipped configs are not in " + dir + " (no " + base +
                            "; EALIO_CONFIG_DIR names their folder): every key not read off the "
                            "bag keeps the reader's default, which fits no sensor in particular");
    return;
  }
  file->SetFrom(dir + "/" + base, "");
  out->base = "config/" + base + " (the shipped config of a " + KindName(kind) + ")";
  if (imu != nullptr && kind != LidarKind::kSpinning && !IsBuiltInImu(lidar, *imu)) {
    file->SetFrom(dir + "/velodyne.yaml", "config/velodyne.yaml: an external IMU's figures",
                  ImuNoiseKeys());
    out->base += ", the IMU's figures from config/velodyne.yaml (an external IMU)";
  }
}

void InferLidarFormat(const std::set<std::string>& missing, const io::ProbedTopic& lidar,
                      Inference* inf) {
  if (missing.count("input.lidar_format")) {
    inf->Add("input.lidar_format", lidar.livox_custom ? "livox" : "pointcloud2", lidar.type);
  }
  if (missing.count("input.point_time")) {
    if (lidar.livox_custom) {
      inf->Add("input.point_time", "auto", "CustomMsg: per-point offset_time");
    } else {
      inf->Add("input.point_time", lidar.point_time,
               lidar.point_time == "none" ? "no known per-point time field: scans taken as "
                                            "instantaneous"
                                          : "the first cloud's per-point time field");
    }
  }
  if (lidar.point_time == "none" && !lidar.livox_custom && missing.count("input.point_time")) {
    inf->out->warnings.push_back(lidar.topic +
                                 ": PointCloud2 without a known per-point time field; "
                                 "scans are not undistorted");
  }
}

// A bag without an IMU runs the LiDAR alone (lio/constant_velocity.h): no unit to read, and
// the body frame is the LiDAR's.
void InferLidarOnlyKeys(const InferenceRequest& request, const std::set<std::string>& missing,
                        const io::ProbedTopic& lidar, const TopicChoice& lidar_choice,
                        Assembly* file, ResolvedConfig* out) {
  Inference inf{file, out};
  if (request.config.empty()) UseShippedConfig(lidar, nullptr, request.config_dir, file, out);
  if (lidar_choice.topic) {
    inf.Add("input.lidar_topic", YamlString(lidar.topic), lidar_choice.why);
  }
  inf.Add("input.imu_topic", "none", "the bag has no sensor_msgs/Imu topic: the LiDAR alone");
  InferLidarFormat(missing, lidar, &inf);
  if (missing.count(kTranslation)) {
    inf.Add(kTranslation, "[0.0, 0.0, 0.0]", "no IMU: the body frame is the LiDAR's");
    inf.Add(kRotation, "[0.0, 0.0, 0.0, 1.0]", "no IMU: the body frame is the LiDAR's");
  }
  out->warnings.push_back(
      "no IMU topic in the bag: running the LiDAR alone (a constant-velocity "
      "motion model; weaker than with an IMU where the geometry degrades)");
}

void InferSensorKeys(const InferenceRequest& request, const std::set<std::string>& missing,
                     Assembly* file, ResolvedConfig* out) {
  const io::BagProbe probe = io::ProbeBag(request.bag);
  Inference inf{file, out};
  // A topic chosen on the command line is checked against the bag like an inferred one.
  if (!request.lidar_topic.empty()) ChooseLidar(probe, request.lidar_topic);
  if (!request.imu_topic.empty()) ChooseImu(probe, "", request.imu_topic);
  std::string lidar_name = request.lidar_topic.empty() ? Unquoted(file->Value("input.lidar_topic"))
                                                       : request.lidar_topic;
  TopicChoice lidar_choice, imu_choice;
  if (missing.count("input.lidar_topic")) {
    lidar_choice = ChooseLidar(probe, "");
    lidar_name = lidar_choice.topic->topic;
  }
  const io::ProbedTopic& lidar = Topic(probe, lidar_name, "LiDAR");
  if (missing.count("input.imu_topic") && !HasImu(probe)) {
    InferLidarOnlyKeys(request, missing, lidar, lidar_choice, file, out);
    return;
  }
  std::string imu_name =
      request.imu_topic.empty() ? Unquoted(file->Value("input.imu_topic")) : request.imu_topic;
  if (missing.count("input.imu_topic")) {
    imu_choice = ChooseImu(probe, lidar_name, "");
    imu_name = imu_choice.topic->topic;
  }
  const io::ProbedTopic& imu = Topic(probe, imu_name, "IMU");
  // The shipped file first: the keys read off the bag replace its values.
  if (request.config.empty()) UseShippedConfig(lidar, &imu, request.config_dir, file, out);
  if (lidar_choice.topic) inf.Add("input.lidar_topic", YamlString(lidar_name), lidar_choice.why);
  if (imu_choice.topic) inf.Add("input.imu_topic", YamlString(imu_name), imu_choice.why);
  InferLidarFormat(missing, lidar, &inf);
  if (missing.count("input.imu_acc_unit")) {
    const UnitChoice u = InferAccUnit(probe, imu);
    inf.Add("input.imu_acc_unit", u.unit, u.why);
  }
  if (missing.count(kTranslation)) InferExtrinsic(probe, lidar, imu, request.config_dir, &inf);
}

std::vector<std::string> Header(const InferenceRequest& request, const ResolvedConfig& out) {
  std::vector<std::string> h = {"ealio configuration of a run on " + request.bag + ",",
                                "every key the reader knows; passed back with --config it "
                                "repeats the run exactly."};
  if (!out.inferred.empty()) h.push_back("Keys marked 'inferred' were read from the bag.");
  if (!request.overrides.empty() || !request.lidar_topic.empty() || !request.imu_topic.empty()) {
    h.push_back("Keys marked 'command line' were set by flags.");
  }
  h.push_back((out.inferred.empty() ? "Its keys come from " : "The others come from ") + out.base +
              ".");
  return h;
}

}  // namespace

const std::vector<std::string>& InferableKeys() {
  static const std::vector<std::string> keys = {
      "input.lidar_topic",  "input.lidar_format", "input.point_time", "input.imu_topic",
      "input.imu_acc_unit", kTranslation,         kRotation};
  return keys;
}

ResolvedConfig ResolveConfig(const InferenceRequest& request) {
  ResolvedConfig out;
  Assembly file(DefaultEntries());
  if (!request.config.empty()) {
    LoadConfig(request.config, false);  // its own errors, named with its own file
    file.SetFrom(request.config, "");
    out.base = request.config + " (the defaults where it leaves a key out)";
  }
  const std::set<std::string> missing = Missing(request);
  if (!missing.empty()) InferSensorKeys(request, missing, &file, &out);
  if (!request.lidar_topic.empty()) {
    file.Set("input.lidar_topic", YamlString(request.lidar_topic), "command line");
  }
  if (!request.imu_topic.empty())
    file.Set("input.imu_topic", YamlString(request.imu_topic), "command line");
  for (const auto& [key, value] : request.overrides) file.Set(key, value, "command line");
  out.yaml = ConfigYaml(file.entries(), Header(request, out));
  out.config = ParseConfig(out.yaml, "config_used.yaml");
  return out;
}

std::vector<std::string> ResolvedConfig::InferredKeys() const {
  std::vector<std::string> keys;
  for (const InferredKey& k : inferred) keys.push_back(k.key);
  return keys;
}

std::string DescribeInference(const ResolvedConfig& resolved) {
  std::ostringstream s;
  if (!resolved.inferred.empty()) {
    s << "configuration read off the bag; every other key from " << resolved.base << ":\n";
  }
  for (const InferredKey& k : resolved.inferred) {
    std::string line = "  " + k.key + ": " + k.value;
    line += std::string(line.size() < 54 ? 54 - line.size() : 1, ' ');
    s << line << "# " << k.why << "\n";
  }
  for (const std::string& w : resolved.warnings) s << "warning: " << w << "\n";
  return s.str();
}

}  // namespace ealio::lio
