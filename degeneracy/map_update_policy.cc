#include "degeneracy/map_update_policy.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "degeneracy/degeneracy_error.h"

namespace ealio::degeneracy {
namespace {

void RequireUnit(double value, const std::string& name) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw DegeneracyError(name + " = " + std::to_string(value) + " is outside [0, 1]");
  }
}

void RequirePositive(double value, const std::string& name) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw DegeneracyError(name + " = " + std::to_string(value) + " must be finite and positive");
  }
}

}  // namespace

MapUpdateParams RecommendedMapUpdateParams(ScoreMapping mapping, MapUpdateMode mode) {
  MapUpdateParams p;
  p.mode = mode;
  switch (mapping) {
    case ScoreMapping::kObservability:
      p.tau_global = 0.62;
      p.protect_confidence = 0.68;
      p.protect_margin = 0.05;
      break;
    case ScoreMapping::kLogObservability:
      break;  // the struct defaults
    case ScoreMapping::kLiteral:
      p.tau_global = 0.0;
      p.protect_confidence = 1.0;
      p.protect_margin = 1.0;
      break;
  }
  return p;
}

MapUpdatePolicy::MapUpdatePolicy(const MapUpdateParams& params) : params_(params) {
  RequireUnit(params.tau_global, "MapUpdateParams.tau_global");
  RequireUnit(params.beta, "MapUpdateParams.beta");
  RequireUnit(params.protect_confidence, "MapUpdateParams.protect_confidence");
  RequireUnit(params.protect_margin, "MapUpdateParams.protect_margin");
  RequirePositive(params.uncertainty_fraction, "MapUpdateParams.uncertainty_fraction");
  RequirePositive(params.uncertainty_lever, "MapUpdateParams.uncertainty_lever");
  RequirePositive(params.voxel_size, "MapUpdateParams.voxel_size");
  RequirePositive(params.direction_max_condition - 1.0,
                  "MapUpdateParams.direction_max_condition (> 1)");
  RequireUnit(params.direction_max_normal_cos, "MapUpdateParams.direction_max_normal_cos");
}

bool MapUpdatePolicy::FrameAccepted(const DegeneracyAssessment& a) const {
  if (params_.mode == MapUpdateMode::kPlain) return true;
  switch (params_.policy) {
    case GatePolicy::kPaper:
    case GatePolicy::kUnmapped:
      return FrameAccepted(a.s_deg);
    case GatePolicy::kUncertainty: {
      const double error =
          std::max(a.sigma_translation, a.sigma_rotation * params_.uncertainty_lever);
      return error <= params_.uncertainty_fraction * params_.voxel_size;
    }
    case GatePolicy::kDirectionAware:
      return true;
  }
  return true;
}

std::vector<Eigen::Vector3d> MapUpdatePolicy::WeakDirections(const DegeneracyAssessment& a) const {
  if (params_.mode == MapUpdateMode::kPlain || params_.policy != GatePolicy::kDirectionAware ||
      !(a.translation.kappa > params_.direction_max_condition)) {
    return {};
  }
  return {a.translation.weakest_direction};
}

std::vector<std::uint8_t> MapUpdatePolicy::InsertablePoints(
    const std::vector<Eigen::Vector3d>& normals_world, const std::vector<std::uint8_t>& has_normal,
    const std::vector<Eigen::Vector3d>& weak) const {
  std::vector<std::uint8_t> ok(normals_world.size(), 1);
  if (weak.empty()) return ok;
  for (size_t i = 0; i < normals_world.size(); ++i) {
    bool independent = i < has_normal.size() && has_normal[i];
    for (const Eigen::Vector3d& d : weak) {
      if (!independent) break;
      independent = std::abs(normals_world[i].dot(d)) <= params_.direction_max_normal_cos;
    }
    ok[i] = independent;
  }
  return ok;
}

bool MapUpdatePolicy::FrameAccepted(double s_deg) const {
  RequireUnit(s_deg, "s_deg");
  if (params_.mode == MapUpdateMode::kPlain) return true;
  return !(s_deg < params_.tau_global);  // eq. (16)
}

VoxelVerdict MapUpdatePolicy::Decide(const std::optional<double>& existing_confidence,
                                     double s_deg) const {
  if (existing_confidence) RequireUnit(*existing_confidence, "voxel confidence");
  RequireUnit(s_deg, "s_deg");
  // A gated scan: refused everywhere (kPaper) or in the voxels the map holds (kUnmapped).
  const bool gates = params_.policy == GatePolicy::kPaper ||
                     (params_.policy == GatePolicy::kUnmapped && existing_confidence);
  if (gates && !FrameAccepted(s_deg)) {
    return {VoxelVerdict::Action::kRefuse, existing_confidence.value_or(0.0)};
  }
  // A new voxel, or the fresh voxel that replaces a collided one: q_v = s_deg.
  if (!existing_confidence) return {VoxelVerdict::Action::kInsert, s_deg};
  const double q = *existing_confidence;
  if (params_.mode == MapUpdateMode::kDegeneracyAware && q >= params_.protect_confidence &&
      q - s_deg > params_.protect_margin) {
    return {VoxelVerdict::Action::kRefuse, q};  // protection: keep the better voxel intact
  }
  return {VoxelVerdict::Action::kInsert, params_.beta * q + (1.0 - params_.beta) * s_deg};  // (17)
}

}  // namespace ealio::degeneracy
