#include "lio/odometry_params.h"

namespace ealio::lio {

const char* ToString(Mode mode) {
  switch (mode) {
    case Mode::kBaseline:
      return "baseline";
    case Mode::kAngle:
      return "angle";
    case Mode::kFull:
      return "full";
  }
  return "?";
}

void ApplyMode(Mode mode, OdometryParams* params) {
  params->estimator.mode = mode;
  params->map_update.mode = mode == Mode::kFull ? degeneracy::MapUpdateMode::kDegeneracyAware
                                                : degeneracy::MapUpdateMode::kPlain;
}

}  // namespace ealio::lio
