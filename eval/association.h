// Timestamp association of an estimated and a reference trajectory, as evo's
// sync.associate_trajectories: the trajectory with fewer poses is matched against the other;
// each of its stamps takes the nearest stamp of the other (the earlier one on a tie), after
// shifting the estimate by t_offset, and the pair is kept if the stamps differ by at most
// t_max_diff. Poses of either trajectory without a partner are dropped (missing stamps);
// jittered stamps are matched as long as the jitter stays within t_max_diff.
#pragma once

#include <cstddef>
#include <vector>

#include "core/types.h"

namespace ealio::eval {

struct AssociationParams {
  double t_max_diff = 0.01;  // s, evo's --t_max_diff
  double t_offset = 0.0;     // s, added to the estimate's stamps (evo's --t_offset)
};

// Matched pairs: est[k] and ref[k] belong together. Each keeps its own stamp (the estimate's
// is not shifted by t_offset). est_index / ref_index point into the input trajectories.
struct Association {
  std::vector<StampedPose> est;
  std::vector<StampedPose> ref;
  std::vector<std::size_t> est_index;
  std::vector<std::size_t> ref_index;
  double max_abs_dt = 0.0;  // largest |t_est + t_offset - t_ref| over the kept pairs
};

// Both trajectories must pass ValidateTrajectory. Throws EvalError(kNoMatches) if no pair is
// found and kBadParameter on a negative or non-finite t_max_diff or a non-finite t_offset.
Association Associate(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref,
                      const AssociationParams& params = {});

}  // namespace ealio::eval
