// Relative pose error over a travelled distance, as evo_rpe --delta D --delta_unit m.
//
// Pairs (i, j) are selected on the path of the estimate (evo's default; the reference's with
// pairs_from_reference, evo's --pairs_from_reference), with L(k) = sum_{m<=k} |p_m - p_{m-1}|
// the accumulated path length:
//  - consecutive (evo's default): walking from pose 0, an index is marked each time the path
//    accumulated since the last mark (or since pose 0) reaches D, and the pairs are the
//    successive marks (m_0, m_1), (m_1, m_2), ... Note that the first pair starts at the first
//    mark, not at pose 0, exactly as evo does.
//  - all pairs (evo's --all_pairs): for every i, the j > i whose L(j) - L(i) is nearest to D
//    (the earliest on a tie), kept if |L(j) - L(i) - D| <= rel_delta_tol * D.
// The error of a pair is E = (T_ref,i^-1 T_ref,j)^-1 (T_est,i^-1 T_est,j); the translation
// error is |t(E)| in m and the rotation error the angle of R(E) in degrees.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "core/types.h"
#include "eval/statistics.h"

namespace ealio::eval {

struct RpeParams {
  double delta = 10.0;         // m of path between the poses of a pair
  double rel_delta_tol = 0.1;  // all-pairs acceptance, relative to delta (evo's default)
  bool all_pairs = false;
  bool pairs_from_reference = false;
};

using IndexPairs = std::vector<std::pair<std::size_t, std::size_t>>;

struct RpeResult {
  IndexPairs pairs;
  std::vector<double> trans_error;    // m
  std::vector<double> rot_error_deg;  // deg
  ErrorStats trans;
  ErrorStats rot_deg;
};

// The pairs of `poses` selected as described above. May be empty. Throws
// EvalError(kBadParameter) if delta is not finite and > 0 or rel_delta_tol is negative.
IndexPairs SelectPairsByPath(const std::vector<StampedPose>& poses, const RpeParams& params);

// `est` and `ref` are associated pose by pose (and est usually aligned; only a Sim(3) scale
// changes the RPE). Throws EvalError(kNoRpePairs) if delta selects no pair.
RpeResult ComputeRpe(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref,
                     const RpeParams& params = {});

}  // namespace ealio::eval
