// The typed error of sim/: a bad scene or suite file, an unknown name, an invalid parameter.
// The message names the file and the key, so the user can fix the input.
#pragma once

#include <stdexcept>
#include <string>

namespace ealio::sim {

class SimError : public std::runtime_error {
 public:
  explicit SimError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace ealio::sim
