#include "eval/rpe.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "eval/ape.h"
#include "eval/eval_error.h"

namespace ealio::eval {
namespace {

void CheckParams(const RpeParams& params) {
  if (!std::isfinite(params.delta) || params.delta <= 0.0) {
    throw EvalError(EvalErrorCode::kBadParameter, "RPE delta must be finite and > 0 (m)");
  }
  if (!std::isfinite(params.rel_delta_tol) || params.rel_delta_tol < 0.0) {
    throw EvalError(EvalErrorCode::kBadParameter, "RPE rel_delta_tol must be finite and >= 0");
  }
}

IndexPairs ConsecutivePairs(const std::vector<StampedPose>& poses, double delta) {
  std::vector<std::size_t> marks;
  double path = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (i > 0) path += (poses[i].p - poses[i - 1].p).norm();
    if (path >= delta) {
      marks.push_back(i);
      path = 0.0;
    }
  }
  IndexPairs pairs;
  for (std::size_t k = 1; k < marks.size(); ++k) pairs.emplace_back(marks[k - 1], marks[k]);
  return pairs;
}

IndexPairs AllPairs(const std::vector<StampedPose>& poses, double delta, double tol) {
  std::vector<double> L(poses.size(), 0.0);
  for (std::size_t i = 1; i < L.size(); ++i) L[i] = L[i - 1] + (poses[i].p - poses[i - 1].p).norm();
  IndexPairs pairs;
  for (std::size_t i = 0; i + 1 < L.size(); ++i) {
    // D(j) = L(j) - L(i) does not decrease with j, so the first j minimising |D(j) - delta|
    // (evo's argmin) is either the first j with D(j) >= delta or the first j whose D equals
    // the D just below it; on a tie the earlier one.
    const auto D = [&](std::size_t j) { return L[j] - L[i]; };
    const auto first = L.begin() + static_cast<std::ptrdiff_t>(i + 1);
    const auto hi = std::partition_point(first, L.end(), [&](const double& l) {
      return D(static_cast<std::size_t>(&l - L.data())) - delta < 0.0;
    });
    std::size_t j = static_cast<std::size_t>(hi - L.begin());
    if (hi != first) {
      const double below = D(j - 1);
      if (hi == L.end() || std::abs(below - delta) <= std::abs(D(j) - delta)) {
        const auto lo = std::partition_point(first, hi, [&](const double& l) {
          return D(static_cast<std::size_t>(&l - L.data())) < below;
        });
        j = static_cast<std::size_t>(lo - L.begin());
      }
    }
    if (std::abs(D(j) - delta) <= tol) pairs.emplace_back(i, j);
  }
  return pairs;
}

}  // namespace

IndexPairs SelectPairsByPath(const std::vector<StampedPose>& poses, const RpeParams& params) {
  CheckParams(params);
  if (poses.size() < 2) return {};
  return params.all_pairs ? AllPairs(poses, params.delta, params.delta * params.rel_delta_tol)
                          : ConsecutivePairs(poses, params.delta);
}

RpeResult ComputeRpe(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref,
                     const RpeParams& params) {
  if (est.empty() || est.size() != ref.size()) {
    throw EvalError(EvalErrorCode::kEmptyTrajectory,
                    "RPE needs two associated, non-empty trajectories of equal length");
  }
  RpeResult r;
  r.pairs = SelectPairsByPath(params.pairs_from_reference ? ref : est, params);
  if (r.pairs.empty()) {
    std::ostringstream os;
    os << "RPE delta = " << params.delta << " m selected no pose pairs on the "
       << (params.pairs_from_reference ? "reference" : "estimate") << " path; try a smaller delta";
    throw EvalError(EvalErrorCode::kNoRpePairs, os.str());
  }
  for (const auto& [i, j] : r.pairs) {
    // Relative motions in the frame of pose i: q_ij = q_i^-1 q_j, t_ij = R_i^T (p_j - p_i).
    const Eigen::Quaterniond qr = ref[i].q.normalized().conjugate() * ref[j].q.normalized();
    const Eigen::Vector3d tr = ref[i].q.normalized().conjugate() * (ref[j].p - ref[i].p);
    const Eigen::Quaterniond qe = est[i].q.normalized().conjugate() * est[j].q.normalized();
    const Eigen::Vector3d te = est[i].q.normalized().conjugate() * (est[j].p - est[i].p);
    // E = T_ref,ij^-1 T_est,ij: t(E) = R_ref,ij^T (te - tr).
    r.trans_error.push_back((qr.conjugate() * (te - tr)).norm());
    r.rot_error_deg.push_back(RotationAngleDeg(qr, qe));
  }
  r.trans = ComputeStats(r.trans_error);
  r.rot_deg = ComputeStats(r.rot_error_deg);
  return r;
}

}  // namespace ealio::eval
