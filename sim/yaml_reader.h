// Checked reading of the simulator's own YAML files (scenes, suites): every key is checked
// against the keys allowed at its place, every value against its type, and an error names
// the file and the key path ("scenes/garden.yaml: ground.resolution: expected a number").
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

namespace ealio::sim {

class YamlReader {
 public:
  YamlReader(const YAML::Node& node, std::string file, std::string path = "")
      : node_(node), file_(std::move(file)), path_(std::move(path)) {}

  // Parses a file; throws SimError naming it if it is missing or not YAML.
  static YamlReader Load(const std::string& file);

  // Throws if the node is a map with a key outside `allowed` (or not a map at all).
  void CheckKeys(std::initializer_list<const char*> allowed) const;
  bool Has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }
  YamlReader operator[](const std::string& key) const;
  YamlReader operator[](size_t index) const;
  size_t size() const;  // of a sequence; throws if not a sequence
  std::vector<std::string> Keys() const;

  double Double(const std::string& key, double fallback) const;
  double Double(const std::string& key) const;
  int Int(const std::string& key, int fallback) const;
  bool Bool(const std::string& key, bool fallback) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  std::string String(const std::string& key) const;
  Eigen::Vector2d Vec2(const std::string& key, const Eigen::Vector2d& fallback) const;
  Eigen::Vector2d Vec2(const std::string& key) const;
  Eigen::Vector3d Vec3(const std::string& key, const Eigen::Vector3d& fallback) const;
  std::vector<double> Doubles(const std::string& key) const;
  // This node as a list of [x, y] points.
  std::vector<Eigen::Vector2d> Points2() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

 private:
  std::string Where(const std::string& key) const;
  YAML::Node Child(const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace ealio::sim
