#include "sim/yaml_reader.h"

#include <cmath>
#include <cstring>

#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

template <typename T>
bool Convert(const YAML::Node& n, T* out) {
  if (!n.IsScalar()) return false;
  try {
    *out = n.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace

YamlReader YamlReader::Load(const std::string& file) {
  try {
    return YamlReader(YAML::LoadFile(file), file);
  } catch (const YAML::BadFile&) {
    throw SimError(file + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw SimError(file + ": not valid YAML: " + e.what());
  }
}

std::string YamlReader::Where(const std::string& key) const {
  if (path_.empty()) return key;
  if (key.empty()) return path_;
  return path_ + "." + key;
}

void YamlReader::Fail(const std::string& key, const std::string& what) const {
  const std::string where = Where(key);
  throw SimError(file_ + ": " + (where.empty() ? "" : where + ": ") + what);
}

void YamlReader::CheckKeys(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) Fail("", "expected a map");
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      Fail(key, "unknown key (allowed here: " + list + ")");
    }
  }
}

YAML::Node YamlReader::Child(const std::string& key) const {
  if (!node_.IsMap()) Fail("", "expected a map");
  return node_[key];
}

YamlReader YamlReader::operator[](const std::string& key) const {
  const YAML::Node child = Child(key);
  if (!child.IsDefined()) Fail(key, "missing");
  return YamlReader(child, file_, Where(key));
}

YamlReader YamlReader::operator[](size_t index) const {
  return YamlReader(node_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

size_t YamlReader::size() const {
  if (!node_.IsSequence()) Fail("", "expected a list");
  return node_.size();
}

std::vector<std::string> YamlReader::Keys() const {
  if (!node_.IsMap()) Fail("", "expected a map");
  std::vector<std::string> keys;
  for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

double YamlReader::Double(const std::string& key, double fallback) const {
  return Has(key) ? Double(key) : fallback;
}

double YamlReader::Double(const std::string& key) const {
  const YAML::Node n = Child(key);
  if (!n.IsDefined()) Fail(key, "missing");
  double v;
  if (!Convert(n, &v) || !std::isfinite(v)) Fail(key, "expected a finite number");
  return v;
}

int YamlReader::Int(const std::string& key, int fallback) const {
  if (!Has(key)) return fallback;
  int v;
  if (!Convert(Child(key), &v)) Fail(key, "expected an integer");
  return v;
}

bool YamlReader::Bool(const std::string& key, bool fallback) const {
  if (!Has(key)) return fallback;
  bool v;
  if (!Convert(Child(key), &v)) Fail(key, "expected true or false");
  return v;
}

std::string YamlReader::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

std::string YamlReader::String(const std::string& key) const {
  const YAML::Node n = Child(key);
  if (!n.IsDefined()) Fail(key, "missing");
  std::string v;
  if (!Convert(n, &v)) Fail(key, "expected a string");
  return v;
}

std::vector<double> YamlReader::Doubles(const std::string& key) const {
  const YAML::Node n = Child(key);
  if (!n.IsDefined()) Fail(key, "missing");
  if (!n.IsSequence()) Fail(key, "expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    double v;
    if (!Convert(n[i], &v) || !std::isfinite(v)) Fail(key, "expected a list of numbers");
    out.push_back(v);
  }
  return out;
}

Eigen::Vector2d YamlReader::Vec2(const std::string& key, const Eigen::Vector2d& fallback) const {
  return Has(key) ? Vec2(key) : fallback;
}

Eigen::Vector2d YamlReader::Vec2(const std::string& key) const {
  const std::vector<double> v = Doubles(key);
  if (v.size() != 2) Fail(key, "expected [x, y]");
  return {v[0], v[1]};
}

Eigen::Vector3d YamlReader::Vec3(const std::string& key, const Eigen::Vector3d& fallback) const {
  if (!Has(key)) return fallback;
  const std::vector<double> v = Doubles(key);
  if (v.size() != 3) Fail(key, "expected [x, y, z]");
  return {v[0], v[1], v[2]};
}

std::vector<Eigen::Vector2d> YamlReader::Points2() const {
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < size(); ++i) {
    const YAML::Node p = node_[i];
    double x, y;
    if (!p.IsSequence() || p.size() != 2 || !Convert(p[0], &x) || !Convert(p[1], &y)) {
      Fail("[" + std::to_string(i) + "]", "expected a point [x, y]");
    }
    out.emplace_back(x, y);
  }
  return out;
}

}  // namespace ealio::sim
