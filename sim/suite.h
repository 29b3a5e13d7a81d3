// A graded suite of simulated sequences (config/suites/NAME.yaml), from easy to severe, for
// the suite runner: each entry names scene, trajectory, sensor, duration and seed, and says
// why it is degenerate. A study suite may also mark, per sequence, the time windows of its
// degenerate stretches and stops, so that errors can be reported before, during and after.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sim/sequence.h"

namespace ealio::sim {

// A window of a sequence, in s of bag time since its start.
struct Stretch {
  double from = 0.0, to = 0.0;
  std::string kind;  // tunnel | sparse | blank_wall | open | stop
};

struct Suite {
  std::string name;
  std::string file;
  std::vector<SequenceSpec> sequences;                    // in file order (easy to severe)
  std::map<std::string, std::vector<Stretch>> stretches;  // by sequence name, if listed
};

// Loads a suite by name (<config_dir>/suites/NAME.yaml) or by .yaml path. Throws SimError
// naming the file and key on an unknown key, a wrong type, a duplicate sequence name or a
// stretch of an unknown kind, empty or outside its sequence's duration.
Suite LoadSuite(const std::string& name_or_path, const std::string& config_dir);

// The sequence called `name`; throws SimError listing the suite's sequences otherwise.
const SequenceSpec& FindSequence(const Suite& suite, const std::string& name);

}  // namespace ealio::sim
