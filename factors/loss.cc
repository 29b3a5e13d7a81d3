#include "factors/loss.h"

#include <cmath>
#include <stdexcept>

namespace ealio::factors {

ceres::LossFunction* MakeLoss(const LossParams& params) {
  if (params.type == LossType::kNone) return nullptr;
  if (!std::isfinite(params.scale) || params.scale <= 0.0) {
    throw std::invalid_argument("MakeLoss: loss scale must be positive and finite, got " +
                                std::to_string(params.scale));
  }
  switch (params.type) {
    case LossType::kHuber:
      return new ceres::HuberLoss(params.scale);
    case LossType::kCauchy:
      return new ceres::CauchyLoss(params.scale);
    case LossType::kNone:
      break;
  }
  throw std::invalid_argument("MakeLoss: unknown loss type");
}

LossType LossTypeFromString(const std::string& name) {
  if (name == "none") return LossType::kNone;
  if (name == "huber") return LossType::kHuber;
  if (name == "cauchy") return LossType::kCauchy;
  throw std::invalid_argument("unknown loss type '" + name + "' (expected none, huber, cauchy)");
}

}  // namespace ealio::factors
