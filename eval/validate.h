// Input checks shared by the evaluation steps: a trajectory that fails them would give a
// silently wrong error figure, so it is rejected with a message naming it.
#pragma once

#include <string>
#include <vector>

#include "core/types.h"

namespace ealio::eval {

// Throws EvalError unless `poses` is non-empty, every stamp, position and quaternion is
// finite, every quaternion has a non-zero norm and the stamps strictly increase.
// `name` ("estimate", "reference") is put in the message.
void ValidateTrajectory(const std::vector<StampedPose>& poses, const std::string& name);

}  // namespace ealio::eval
