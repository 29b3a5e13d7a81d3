// The degeneracy-guided voxel map update of the paper's Sec. III-C-2, as a pure policy: it
// decides, it does not own the map. The pipeline drives mapping::VoxelMap::Insert with a lambda
// that calls Decide for each voxel touched by a scan; degeneracy/ does not include mapping/,
// hence the plain types here.
//
// Rules (degeneracy-aware mode):
//   frame gate (eq. 16)   s_deg < tau_global: the scan is not inserted at all.
//   new voxel             q_v = s_deg. A hash collision is handled by the map, which drops the
//                         old voxel and asks for a new one, so a replaced voxel also starts at
//                         q_v = s_deg (paper, rule 1).
//   more points (eq. 17)  q_v <- beta q_v + (1 - beta) s_deg.
//   protection            an existing voxel with q_v >= protect_confidence is not diluted by a
//                         scan much worse than it: refused when q_v - s_deg > protect_margin.
//                         The paper's "allowing updates only when incoming measurements are
//                         sufficiently reliable" names the aim, not the rule; this is ealio's
//                         choice. A refused voxel keeps its points and its q_v.
// Plain mode (the iG-LIO-like baseline and the "w/o Deg" ablation): every scan and every point is
// inserted; q_v is still tracked with the same arithmetic, so the two modes differ only in what
// they refuse.
//
// Thresholds live on the scale of the score mapping. The struct defaults suit the default score
// (ScoreMapping::kLogObservability, log_decades = 2, alpha = 0.5, gamma = 0.7). The gate is set
// where a scan whose rotation and translation blocks both have kappa = 100 (a direction with 1%
// of the strongest one's information) and perfectly aligned normals would score:
// tau = gamma exp(-1) + (1 - gamma) = 0.56. Under eq. (11)'s own shape (kObservability) the
// score saturates at kappa ~ 20, so no threshold there separates a well-conditioned outdoor
// scan (kappa 5-50) from a degenerate one; there the demo's scans scored about 0.6 against the
// 0.62 that the test scenes suggest, and a third of them were gated.
// RecommendedMapUpdateParams gives consistent thresholds for each mapping.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "degeneracy/degeneracy_score.h"

namespace ealio::degeneracy {

enum class MapUpdateMode { kPlain, kDegeneracyAware };

// Which scans, and which of their points, the degeneracy-aware update lets in:
//   kPaper           eq. (16): the scan enters when s_deg >= tau_global, whole or not at all.
//   kUncertainty     the scan enters when the pose's expected error (DegeneracyAssessment's
//                    sigmas: translation, and rotation times uncertainty_lever) is at most
//                    uncertainty_fraction of the map's voxel size. Unlike a condition number
//                    it tells a well-observed scan with one weaker axis from a lost one.
//   kDirectionAware  every scan enters, but while the scan is weak along a translation
//                    direction d (kappa_t > direction_max_condition, d its weakest direction)
//                    only the points whose surface normal is perpendicular to d (within
//                    direction_max_normal_cos) do: their place on their surface does not
//                    depend on the error along d. The map keeps growing where the paper's
//                    gate starves it.
//   kUnmapped        eq. (16)'s verdict, applied to the map's existing voxels only: a scan it
//                    gates cannot add to, dilute or replace a voxel the map holds, but still
//                    maps space the map has not seen (new voxels at q_v = s_deg; a hash
//                    collision replaces its bucket's voxel, as under every policy). What a
//                    poorly constrained scan can corrupt is the structure later scans match
//                    against; withholding its view of new space only starves the map ahead
//                    of the platform (a tunnel, a meadow crossed once).
// Voxel confidence (eq. 17) and protection apply under all four.
enum class GatePolicy { kPaper, kUncertainty, kDirectionAware, kUnmapped };

struct MapUpdateParams {
  MapUpdateMode mode = MapUpdateMode::kDegeneracyAware;
  double tau_global = 0.56;                   // eq. (16)
  double beta = 0.8;                          // eq. (17): weight kept by the old confidence
  double protect_confidence = 0.80;           // a voxel at or above this is protected ...
  double protect_margin = 0.10;               // ... from scans scoring more than this below it
  GatePolicy policy = GatePolicy::kUnmapped;  // the tables: docs/results.md
  double uncertainty_fraction = 0.1;          // kUncertainty: of voxel_size
  double uncertainty_lever = 10.0;            // m; kUncertainty: a rotation error's reach
  double voxel_size = 0.5;                    // m, the map's (the config copies map.voxel_size)
  double direction_max_condition = 100.0;     // kDirectionAware
  double direction_max_normal_cos = 0.259;    // kDirectionAware: cos(75 deg)
};

struct VoxelVerdict {
  enum class Action { kInsert, kRefuse };
  Action action = Action::kInsert;
  double confidence = 0.0;  // the voxel's q_v after this scan (unchanged when refused)
};

// Thresholds consistent with a score mapping at alpha = 0.5, gamma = 0.7 (checked on the test
// scenes: the room passes, the corridor and the plane are gated):
//   kObservability     tau 0.62, protect q >= 0.68 against scans more than 0.05 below;
//   kLogObservability  tau 0.56, protect q >= 0.80 against scans more than 0.10 below;
//   kLiteral           tau 0 and no protection: the printed eq. (11) gives the well-conditioned
//                      scans the LOW scores, so no gate in the paper's direction (s < tau drops
//                      the scan) is meaningful; the map update is left open.
MapUpdateParams RecommendedMapUpdateParams(ScoreMapping mapping,
                                           MapUpdateMode mode = MapUpdateMode::kDegeneracyAware);

class MapUpdatePolicy {
 public:
  // Throws DegeneracyError naming the field if a parameter is out of range.
  explicit MapUpdatePolicy(const MapUpdateParams& params = {});

  // Eq. (16): whether a scan with this score may enter the map at all. Always true in plain
  // mode. Throws DegeneracyError if s_deg is not in [0, 1].
  bool FrameAccepted(double s_deg) const;
  // The gate of the configured policy (see GatePolicy); eq. (16) under kPaper.
  bool FrameAccepted(const DegeneracyAssessment& assessment) const;
  // Whether a scan the gate refuses still fills the voxels the map does not hold (kUnmapped);
  // the caller then inserts it at its own score and Decide refuses the existing voxels.
  bool GatedScansFillUnmapped() const {
    return params_.mode == MapUpdateMode::kDegeneracyAware &&
           params_.policy == GatePolicy::kUnmapped;
  }
  // kDirectionAware: the world directions along which the scan's points must be independent
  // of the pose error; empty when the scan is not weak or under the other policies.
  std::vector<Eigen::Vector3d> WeakDirections(const DegeneracyAssessment& assessment) const;
  // Per point, 1 when it may enter: its normal (world frame, valid where has_normal) is
  // within direction_max_normal_cos of perpendicular to every weak direction. All 1 for no
  // weak direction; a point without a normal cannot show it is safe and is withheld.
  std::vector<std::uint8_t> InsertablePoints(const std::vector<Eigen::Vector3d>& normals_world,
                                             const std::vector<std::uint8_t>& has_normal,
                                             const std::vector<Eigen::Vector3d>& weak) const;

  // The verdict for one voxel touched by a scan: existing_confidence is the voxel's q_v, or empty
  // for a voxel about to be created (including a collision replacement). Under kPaper it
  // refuses everything of a scan eq. (16) gates, so a decider that calls only Decide is
  // enough; under kUnmapped it refuses only the existing voxels of such a scan; under the
  // other two the caller applies the gate first. Throws DegeneracyError if
  // s_deg or the confidence is not in [0, 1].
  VoxelVerdict Decide(const std::optional<double>& existing_confidence, double s_deg) const;

  const MapUpdateParams& params() const { return params_; }

 private:
  MapUpdateParams params_;
};

}  // namespace ealio::degeneracy
