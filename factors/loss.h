// Robust losses for the residual types, as Ceres loss functions.
#pragma once

#include <string>

#include <ceres/loss_function.h>

namespace ealio::factors {

enum class LossType { kNone, kHuber, kCauchy };

struct LossParams {
  LossType type = LossType::kNone;
  double scale = 1.0;  // the residual norm where the loss departs from quadratic
};

// A new loss for `params` (nullptr for kNone, which Ceres reads as the plain square). The
// caller owns it (a ceres::Problem takes ownership by default). Throws std::invalid_argument
// on a non-positive or non-finite scale.
ceres::LossFunction* MakeLoss(const LossParams& params);

// "none", "huber" or "cauchy" (the spelling used by the config files). Throws
// std::invalid_argument naming the unknown string.
LossType LossTypeFromString(const std::string& name);

}  // namespace ealio::factors
