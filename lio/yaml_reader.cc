#include "lio/yaml_reader.h"

#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace ealio::lio {
namespace {

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}

// Every leaf key of a map (dotted), so unread ones can be reported.
void CollectLeaves(const YAML::Node& node, const std::string& prefix,
                   std::vector<std::string>* out) {
  if (!node.IsMap()) {
    out->push_back(prefix);
    return;
  }
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    CollectLeaves(kv.second, prefix.empty() ? key : prefix + "." + key, out);
  }
}

YAML::Node Parse(const std::string& text, const std::string& name) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap() && !root.IsNull()) {
      throw ConfigError(name + ": the top level must be a map of keys");
    }
    return root;
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ": invalid YAML: " + e.what());
  }
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

YamlReader::YamlReader(const std::string& path) : YamlReader(ReadFile(path), path) {}

YamlReader::YamlReader(const std::string& text, const std::string& name)
    : name_(name), root_(std::make_unique<YAML::Node>(Parse(text, name))) {}

YamlReader::~YamlReader() = default;

std::unique_ptr<YAML::Node> YamlReader::Find(const std::string& key) const {
  // YAML::Node assignment rebinds in yaml-cpp, so walk with fresh nodes, never by assignment.
  std::vector<YAML::Node> path{*root_};
  for (const std::string& part : SplitKey(key)) {
    const YAML::Node& cur = path.back();
    if (!cur.IsMap() || !cur[part]) return nullptr;
    path.push_back(cur[part]);
  }
  return std::make_unique<YAML::Node>(path.back());
}

bool YamlReader::Has(const std::string& key) const { return Find(key) != nullptr; }

void YamlReader::TypeError(const std::string& key, const std::string& expected) const {
  throw ConfigError(name_ + ": key '" + key + "' must be " + expected);
}

namespace {
template <typename T>
bool ReadScalar(const YAML::Node* node, T* value) {
  if (!node->IsScalar()) return false;
  try {
    *value = node->as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}
}  // namespace

bool YamlReader::Read(const std::string& key, bool* value) {
  auto node = Find(key);
  if (!node) return false;
  used_.insert(key);
  if (!ReadScalar(node.get(), value)) TypeError(key, "true or false");
  return true;
}

bool YamlReader::Read(const std::string& key, int* value) {
  auto node = Find(key);
  if (!node) return false;
  used_.insert(key);
  if (!ReadScalar(node.get(), value)) TypeError(key, "an integer");
  return true;
}

bool YamlReader::Read(const std::string& key, double* value) {
  auto node = Find(key);
  if (!node) return false;
  used_.insert(key);
  if (!ReadScalar(node.get(), value)) TypeError(key, "a number");
  return true;
}

bool YamlReader::Read(const std::string& key, std::string* value) {
  auto node = Find(key);
  if (!node) return false;
  used_.insert(key);
  if (!ReadScalar(node.get(), value)) TypeError(key, "a string");
  return true;
}

bool YamlReader::Read(const std::string& key, std::vector<double>* value) {
  auto node = Find(key);
  if (!node) return false;
  used_.insert(key);
  if (!node->IsSequence()) TypeError(key, "a list of numbers");
  value->clear();
  for (const auto& item : *node) {
    double v = 0.0;
    if (!ReadScalar(&item, &v)) TypeError(key, "a list of numbers");
    value->push_back(v);
  }
  return true;
}

bool YamlReader::Read(const std::string& key, Eigen::Vector3d* value) {
  std::vector<double> v;
  if (!Read(key, &v)) return false;
  if (v.size() != 3) TypeError(key, "a list of 3 numbers");
  *value = Eigen::Vector3d(v[0], v[1], v[2]);
  return true;
}

bool YamlReader::ReadChoice(const std::string& key, const std::vector<std::string>& choices,
                            std::string* value) {
  std::string s;
  if (!Read(key, &s)) return false;
  for (const std::string& c : choices) {
    if (c == s) {
      *value = s;
      return true;
    }
  }
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw ConfigError(name_ + ": key '" + key + "' is '" + s + "', expected one of: " + list);
}

void YamlReader::CheckAllKeysUsed() const {
  std::vector<std::string> leaves;
  if (root_->IsMap()) CollectLeaves(*root_, "", &leaves);
  for (const std::string& leaf : leaves) {
    if (!used_.count(leaf)) throw ConfigError(name_ + ": unknown key '" + leaf + "'");
  }
}

}  // namespace ealio::lio
