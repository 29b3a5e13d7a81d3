#include "lio/yaml_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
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

// No configuration comes near these; YAML aliases can exceed them (a map that contains
// itself, or maps of maps that repeat one another), which would never finish.
constexpr int kMaxDepth = 16;
constexpr size_t kMaxLeaves = 10000;

// Every leaf key of a map (dotted), so unread ones can be reported. Throws ConfigError for a
// key that is not a plain scalar, and past the limits above.
void CollectLeaves(const YAML::Node& node, const std::string& prefix, const std::string& name,
                   int depth, std::vector<std::string>* out) {
  if (!node.IsMap()) {
    if (out->size() == kMaxLeaves) throw ConfigError(name + ": more keys than a configuration has");
    out->push_back(prefix);
    return;
  }
  if (depth == kMaxDepth) {
    throw ConfigError(name + ": key '" + prefix + "' is nested too deeply");
  }
  std::set<std::string> keys;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) {
      throw ConfigError(name + ": " +
                        (prefix.empty() ? "a top-level key" : "a key under '" + prefix + "'") +
                        " is a list or a map, not a name");
    }
    const std::string key = kv.first.Scalar();
    // yaml-cpp keeps the first of two equal keys and ignores the second: whichever the
    // writer meant, one of them would be silently lost.
    if (!keys.insert(key).second) {
      throw ConfigError(name + ": key '" + (prefix.empty() ? key : prefix + "." + key) +
                        "' appears twice");
    }
    CollectLeaves(kv.second, prefix.empty() ? key : prefix + "." + key, name, depth + 1, out);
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
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path + ": is a directory, not a configuration file");
  }
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A configuration file without a single key would run on the defaults of every module,
// which match no sensor in particular.
YAML::Node ParseFile(const std::string& path) {
  YAML::Node root = Parse(ReadFile(path), path);
  if (!root.IsMap() || root.size() == 0) throw ConfigError(path + ": the file has no keys");
  return root;
}

}  // namespace

YamlReader::YamlReader(const std::string& path)
    : name_(path), root_(std::make_unique<YAML::Node>(ParseFile(path))) {
  CheckKeys();
}

YamlReader::YamlReader(const std::string& text, const std::string& name)
    : name_(name), root_(std::make_unique<YAML::Node>(Parse(text, name))) {
  CheckKeys();
}

void YamlReader::CheckKeys() const {
  std::vector<std::string> leaves;
  if (root_->IsMap()) CollectLeaves(*root_, "", name_, 0, &leaves);
}

YamlReader::~YamlReader() = default;

std::vector<std::pair<std::string, std::string>> YamlReader::LeafTexts() const {
  std::vector<std::string> leaves;
  if (root_->IsMap()) CollectLeaves(*root_, "", name_, 0, &leaves);
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& key : leaves) {
    YAML::Emitter e;
    e << YAML::Flow << *Find(key);
    out.emplace_back(key, e.c_str());
  }
  return out;
}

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
// A number in a configuration is a quantity: .nan and .inf are never meant.
bool ReadFinite(const YAML::Node* node, double* value) {
  return ReadScalar(node, value) && std::isfinite(*value);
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
  if (!ReadFinite(node.get(), value)) TypeError(key, "a finite number");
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
  if (!node->IsSequence()) TypeError(key, "a list of finite numbers");
  value->clear();
  for (const auto& item : *node) {
    double v = 0.0;
    if (!ReadFinite(&item, &v)) TypeError(key, "a list of finite numbers");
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
  if (root_->IsMap()) CollectLeaves(*root_, "", name_, 0, &leaves);
  for (const std::string& leaf : leaves) {
    if (!used_.count(leaf)) throw ConfigError(name_ + ": unknown key '" + leaf + "'");
  }
}

}  // namespace ealio::lio
