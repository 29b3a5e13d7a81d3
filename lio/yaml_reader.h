// A strict YAML reader: every key read is recorded, and whatever the file holds that nobody
// read is an error, so a misspelt key never silently falls back to its default.
#pragma once

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace YAML {
class Node;
}

namespace ealio::lio {

// A configuration error names the file and the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class YamlReader {
 public:
  // Loads `path`; throws ConfigError if it is missing, a directory, empty or not valid YAML.
  // Both constructors throw for a key that appears twice in one map.
  explicit YamlReader(const std::string& path);
  // Parses YAML text; `name` stands for the file in messages.
  YamlReader(const std::string& text, const std::string& name);
  ~YamlReader();

  const std::string& name() const { return name_; }
  bool Has(const std::string& key) const;

  // Reads the value at a dotted key ("estimator.window_size") into *value when present;
  // a present key of the wrong type is an error. Returns whether the key was present.
  bool Read(const std::string& key, bool* value);
  bool Read(const std::string& key, int* value);
  bool Read(const std::string& key, double* value);
  bool Read(const std::string& key, std::string* value);
  bool Read(const std::string& key, std::vector<double>* value);
  bool Read(const std::string& key, Eigen::Vector3d* value);
  // As Read, but a missing key is an error.
  template <typename T>
  void Require(const std::string& key, T* value) {
    if (!Read(key, value)) throw ConfigError(name_ + ": missing required key '" + key + "'");
  }
  // Reads a string that must be one of `choices`.
  bool ReadChoice(const std::string& key, const std::vector<std::string>& choices,
                  std::string* value);

  // Every leaf key of the file (dotted), in the file's order, with its value as flow YAML
  // as the file writes it (a number keeps its digits, a list its items').
  std::vector<std::pair<std::string, std::string>> LeafTexts() const;

  // Throws ConfigError naming the first key present in the file that was never read.
  void CheckAllKeysUsed() const;

 private:
  std::unique_ptr<YAML::Node> Find(const std::string& key) const;
  // The structure checks of every key (duplicates, nesting, limits), at load.
  void CheckKeys() const;
  [[noreturn]] void TypeError(const std::string& key, const std::string& expected) const;

  std::string name_;
  std::unique_ptr<YAML::Node> root_;
  std::set<std::string> used_;
};

}  // namespace ealio::lio
