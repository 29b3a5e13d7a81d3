#include "eval/eval_error.h"

namespace ealio::eval {

const char* ToString(EvalErrorCode code) {
  switch (code) {
    case EvalErrorCode::kEmptyTrajectory:
      return "empty-trajectory";
    case EvalErrorCode::kBadTimestamps:
      return "bad-timestamps";
    case EvalErrorCode::kBadPose:
      return "bad-pose";
    case EvalErrorCode::kNoMatches:
      return "no-matches";
    case EvalErrorCode::kDegenerate:
      return "degenerate";
    case EvalErrorCode::kNoRpePairs:
      return "no-rpe-pairs";
    case EvalErrorCode::kBadParameter:
      return "bad-parameter";
    case EvalErrorCode::kWriteFailed:
      return "write-failed";
  }
  return "unknown";
}

}  // namespace ealio::eval
