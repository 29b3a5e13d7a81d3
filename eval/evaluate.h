// The whole evaluation of one estimated trajectory against its reference, in the order evo_ape
// and evo_rpe apply the steps: body-frame transform (estimate -> ground-truth frame),
// timestamp association, alignment, APE, RPE.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/types.h"
#include "eval/alignment.h"
#include "eval/ape.h"
#include "eval/association.h"
#include "eval/rpe.h"

namespace ealio::eval {

struct EvalParams {
  AssociationParams association;
  // T_est_ref: the ground-truth body frame in the estimated body frame (BotanicGarden:
  // T_imu_gt = T_imu_vlp16), applied as T_world_ref = T_world_est * T_est_ref.
  Eigen::Isometry3d T_est_ref = Eigen::Isometry3d::Identity();
  AlignMode align = AlignMode::kSe3;
  RpeParams rpe;
  bool compute_rpe = true;
};

struct EvalResult {
  EvalParams params;
  std::size_t num_est = 0;  // poses in the estimate as given
  std::size_t num_ref = 0;  // poses in the reference as given
  Association association;  // est already mapped by T_est_ref, not yet aligned
  Sim3 alignment;
  std::vector<StampedPose> est_aligned;  // association.est moved by `alignment`
  ApeResult ape;
  bool has_rpe = false;
  RpeResult rpe;
  std::string rpe_skipped;  // why RPE was not computed (empty if it was or was not asked)
};

// Throws EvalError on bad input (empty or unordered trajectories, no matches, degenerate
// alignment, bad parameters). A delta that selects no RPE pair does not fail the evaluation:
// has_rpe is then false and rpe_skipped says why.
EvalResult Evaluate(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref,
                    const EvalParams& params = {});

}  // namespace ealio::eval
