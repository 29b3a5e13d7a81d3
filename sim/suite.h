// A graded suite of simulated sequences (config/suites/NAME.yaml), from easy to severe, for
// the suite runner: each entry names scene, trajectory, sensor, duration and seed, and says
// why it is degenerate.
#pragma once

#include <string>
#include <vector>

#include "sim/sequence.h"

namespace ealio::sim {

struct Suite {
  std::string name;
  std::string file;
  std::vector<SequenceSpec> sequences;  // in file order (easy to severe)
};

// Loads a suite by name (<config_dir>/suites/NAME.yaml) or by .yaml path. Throws SimError
// naming the file and key on an unknown key, a wrong type or a duplicate sequence name.
Suite LoadSuite(const std::string& name_or_path, const std::string& config_dir);

// The sequence called `name`; throws SimError listing the suite's sequences otherwise.
const SequenceSpec& FindSequence(const Suite& suite, const std::string& name);

}  // namespace ealio::sim
