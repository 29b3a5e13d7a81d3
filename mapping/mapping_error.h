// The exception mapping/ throws on bad input: parameters out of range, a decider returning a
// non-finite confidence, mismatched array sizes. The message names the offending input.
#pragma once

#include <stdexcept>
#include <string>

namespace ealio::mapping {

class MappingError : public std::invalid_argument {
 public:
  explicit MappingError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace ealio::mapping
