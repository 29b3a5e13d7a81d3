// The exception degeneracy/ throws on bad input (non-finite Hessians, scores outside [0, 1],
// parameters out of range). The message names the offending input.
#pragma once

#include <stdexcept>
#include <string>

namespace ealio::degeneracy {

class DegeneracyError : public std::invalid_argument {
 public:
  explicit DegeneracyError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace ealio::degeneracy
