#include "eval/evaluate.h"

#include "eval/eval_error.h"
#include "eval/frames.h"
#include "eval/validate.h"

namespace ealio::eval {

EvalResult Evaluate(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref,
                    const EvalParams& params) {
  ValidateTrajectory(est, "estimate");
  ValidateTrajectory(ref, "reference");
  EvalResult r;
  r.params = params;
  r.num_est = est.size();
  r.num_ref = ref.size();
  r.association = Associate(ApplyBodyTransform(est, params.T_est_ref), ref, params.association);
  r.alignment = ComputeAlignment(r.association.est, r.association.ref, params.align);
  r.est_aligned = ApplyAlignment(r.alignment, r.association.est);
  r.ape = ComputeApe(r.est_aligned, r.association.ref);
  if (params.compute_rpe) {
    try {
      r.rpe = ComputeRpe(r.est_aligned, r.association.ref, params.rpe);
      r.has_rpe = true;
    } catch (const EvalError& e) {
      if (e.code() != EvalErrorCode::kNoRpePairs) throw;
      r.rpe_skipped = e.what();
    }
  }
  return r;
}

}  // namespace ealio::eval
