// The typed error of eval/: every failure names the trajectory or parameter at fault.
#pragma once

#include <stdexcept>
#include <string>

namespace ealio::eval {

enum class EvalErrorCode {
  kEmptyTrajectory,  // a trajectory has no poses
  kBadTimestamps,    // a stamp is not finite or the stamps do not strictly increase
  kBadPose,          // a position or quaternion is not finite, or the quaternion is zero
  kNoMatches,        // association found no pose pairs within t_max_diff
  kDegenerate,       // alignment is not determined (too few or collinear positions)
  kNoRpePairs,       // the RPE delta selected no pose pairs
  kBadParameter,     // a parameter is out of range or does not parse
  kWriteFailed,      // a result file could not be written
};

// Returns a short stable name for an error code ("no-matches", "degenerate", ...).
const char* ToString(EvalErrorCode code);

class EvalError : public std::runtime_error {
 public:
  EvalError(EvalErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  EvalErrorCode code() const { return code_; }

 private:
  EvalErrorCode code_;
};

}  // namespace ealio::eval
