#include "eval/ape.h"

#include <cmath>

#include "eval/eval_error.h"

namespace ealio::eval {

double RotationAngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
  // q and -q are the same rotation: |w| picks the angle in [0, pi].
  const double angle = 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
  return angle * 180.0 / M_PI;
}

ApeResult ComputeApe(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref) {
  if (est.empty() || est.size() != ref.size()) {
    throw EvalError(EvalErrorCode::kEmptyTrajectory,
                    "APE needs two associated, non-empty trajectories of equal length (got " +
                        std::to_string(est.size()) + " and " + std::to_string(ref.size()) + ")");
  }
  ApeResult r;
  r.trans_error.reserve(est.size());
  r.rot_error_deg.reserve(est.size());
  for (std::size_t k = 0; k < est.size(); ++k) {
    r.trans_error.push_back((est[k].p - ref[k].p).norm());
    r.rot_error_deg.push_back(RotationAngleDeg(ref[k].q, est[k].q));
  }
  r.trans = ComputeStats(r.trans_error);
  r.rot_deg = ComputeStats(r.rot_error_deg);
  return r;
}

}  // namespace ealio::eval
