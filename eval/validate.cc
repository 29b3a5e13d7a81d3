#include "eval/validate.h"

#include <cmath>
#include <sstream>

#include "eval/eval_error.h"

namespace ealio::eval {
namespace {

std::string Where(const std::string& name, std::size_t i, double time) {
  std::ostringstream os;
  os.precision(17);
  os << name << " pose " << i << " (t = " << time << ")";
  return os.str();
}

}  // namespace

void ValidateTrajectory(const std::vector<StampedPose>& poses, const std::string& name) {
  if (poses.empty()) {
    throw EvalError(EvalErrorCode::kEmptyTrajectory, name + " trajectory has no poses");
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const StampedPose& pose = poses[i];
    if (!std::isfinite(pose.time)) {
      throw EvalError(EvalErrorCode::kBadTimestamps,
                      Where(name, i, pose.time) + ": stamp is not finite");
    }
    if (i > 0 && !(pose.time > poses[i - 1].time)) {
      throw EvalError(EvalErrorCode::kBadTimestamps,
                      Where(name, i, pose.time) + ": stamps must strictly increase");
    }
    if (!pose.p.allFinite() || !pose.q.coeffs().allFinite()) {
      throw EvalError(EvalErrorCode::kBadPose, Where(name, i, pose.time) + ": non-finite pose");
    }
    if (pose.q.norm() < 1e-9) {
      throw EvalError(EvalErrorCode::kBadPose, Where(name, i, pose.time) + ": zero quaternion");
    }
  }
}

}  // namespace ealio::eval
