#include "eval/association.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "eval/eval_error.h"
#include "eval/validate.h"

namespace ealio::eval {
namespace {

// Index into `stamps` (strictly increasing) nearest to `t`; on a tie the earlier index,
// like numpy.argmin over |stamps - t|.
std::size_t Nearest(const std::vector<double>& stamps, double t) {
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
  if (it == stamps.begin()) return 0;
  if (it == stamps.end()) return stamps.size() - 1;
  const std::size_t hi = static_cast<std::size_t>(it - stamps.begin());
  return (t - stamps[hi - 1] <= stamps[hi] - t) ? hi - 1 : hi;
}

std::vector<double> Stamps(const std::vector<StampedPose>& poses, double shift) {
  std::vector<double> out;
  out.reserve(poses.size());
  for (const StampedPose& p : poses) out.push_back(p.time + shift);
  return out;
}

void CheckParams(const AssociationParams& params) {
  if (!std::isfinite(params.t_max_diff) || params.t_max_diff < 0.0) {
    throw EvalError(EvalErrorCode::kBadParameter, "t_max_diff must be finite and >= 0");
  }
  if (!std::isfinite(params.t_offset)) {
    throw EvalError(EvalErrorCode::kBadParameter, "t_offset must be finite");
  }
}

}  // namespace

Association Associate(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref,
                      const AssociationParams& params) {
  CheckParams(params);
  ValidateTrajectory(est, "estimate");
  ValidateTrajectory(ref, "reference");
  // evo matches the shorter against the longer one (the estimate is the "short" one on a tie).
  const bool est_longer = est.size() > ref.size();
  const std::vector<double> est_t = Stamps(est, params.t_offset);
  const std::vector<double> ref_t = Stamps(ref, 0.0);
  const std::vector<double>& short_t = est_longer ? ref_t : est_t;
  const std::vector<double>& long_t = est_longer ? est_t : ref_t;

  Association a;
  for (std::size_t i = 0; i < short_t.size(); ++i) {
    const std::size_t j = Nearest(long_t, short_t[i]);
    const double dt = std::abs(long_t[j] - short_t[i]);
    if (dt > params.t_max_diff) continue;
    const std::size_t ie = est_longer ? j : i;
    const std::size_t ir = est_longer ? i : j;
    a.est.push_back(est[ie]);
    a.ref.push_back(ref[ir]);
    a.est_index.push_back(ie);
    a.ref_index.push_back(ir);
    a.max_abs_dt = std::max(a.max_abs_dt, dt);
  }
  if (a.est.empty()) {
    std::ostringstream os;
    os << std::fixed;
    os.precision(6);
    os << "no matching timestamps between estimate (" << est.size() << " poses, "
       << est.front().time << " .. " << est.back().time << " s) and reference (" << ref.size()
       << " poses, " << ref.front().time << " .. " << ref.back().time << " s) with t_max_diff "
       << params.t_max_diff << " s and t_offset " << params.t_offset << " s";
    throw EvalError(EvalErrorCode::kNoMatches, os.str());
  }
  return a;
}

}  // namespace ealio::eval
