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

mapping::VoxelMapParams MapParams(const OdometryParams& params) {
  mapping::VoxelMapParams map = params.map;
  map.keep_beams = params.correspondence.range_sigma > 0.0;
  return map;
}

void ApplyMode(Mode mode, OdometryParams* params) {
  params->estimator.mode = mode;
  params->map_update.mode = mode == Mode::kFull ? degeneracy::MapUpdateMode::kDegeneracyAware
                                                : degeneracy::MapUpdateMode::kPlain;
}

}  // namespace ealio::lio
