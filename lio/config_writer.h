// A Config written back as a configuration file: every key the reader (lio/config.h) knows,
// each value in as many digits as reading it back needs to give the same number, so the
// file reproduces the configuration exactly.
#pragma once

#include <string>
#include <vector>

#include "lio/config.h"

namespace ealio::lio {

// One key of a file: dotted name, its value as YAML text, and a comment ("" for none).
struct ConfigEntry {
  std::string key;
  std::string value;
  std::string comment;
};

// Every key of `c`, in the order of the shipped config/*.yaml.
std::vector<ConfigEntry> ConfigEntries(const Config& c);

// The entries nested into sections as the shipped files are (a key's sections must follow
// one another, as ConfigEntries' do), below `header`, each line of which becomes a comment.
std::string ConfigYaml(const std::vector<ConfigEntry>& entries,
                       const std::vector<std::string>& header);

// A string as a double-quoted YAML scalar.
std::string YamlString(const std::string& s);
// A double as the shortest text that reads back as the same double ("0.04165", "1e-06").
std::string YamlNumber(double v);

}  // namespace ealio::lio
