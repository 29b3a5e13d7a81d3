// The Hessian-based degeneracy score of the paper's Sec. III-C, eqs. (10)-(15).
//
// Input: the 6x6 tangent Hessian H = sum J^T J of the LiDAR residuals at the newest pose, in
// the order of core/pose.h ([dp, dtheta]: H_tt = H.block<3,3>(kPos, kPos), H_rr =
// H.block<3,3>(kRot, kRot)), and the mean angle residual e_theta_bar of eq. (13).
//
// Score direction. Eq. (11) as printed, s = 1 - exp(-(1 - 1/max(kappa, 1))), is 0 at kappa = 1
// and rises to 1 - 1/e as kappa -> inf: it grows with ill-conditioning. The text beside it says
// the scores "decrease monotonically as the system becomes more ill-conditioned", and the frame
// gate s_deg < tau_global disables the map update, so a LOW s_deg must mean degenerate. Read
// literally, the gate would drop the well-conditioned scans. ealio therefore implements the
// text's intent and keeps the printed formula behind a switch:
//
//   kObservability:           s = exp(-(1 - 1/max(kappa, 1)))   in (1/e, 1], 1 at kappa = 1,
//                             strictly decreasing. It is exactly 1 - s_literal, i.e. eq. (11)'s
//                             own bounded shape turned the right way up.
//   kLiteral:                 s = 1 - exp(-(1 - 1/max(kappa, 1)))  in [0, 1 - 1/e), increasing
//                             (eq. (11) as printed; only for reproducing the formula).
//   kLogObservability         s = exp(-log10(max(kappa, 1)) / log_decades)  in (0, 1],
//   (default):                decreasing. 1/kappa saturates once kappa > ~20, so the two
//                             mappings above barely separate kappa = 50 from kappa = 1e6 and
//                             a gate on them drops well-conditioned outdoor scans (kappa 5-50);
//                             this one keeps resolving degeneracy over many decades. It is
//                             ealio's choice, not the paper's formula (see map_update_policy.h
//                             for the gate it implies).
//
// The angle score s_angle = exp(-e_theta_bar) (eq. 14) already decreases with misalignment, so
// under the default every score in this file reads "1 = well constrained".
#pragma once

#include <limits>
#include <optional>

#include <Eigen/Core>

namespace ealio::degeneracy {

enum class ScoreMapping { kObservability, kLiteral, kLogObservability };

struct DegeneracyParams {
  double alpha = 0.5;     // eq. (12): weight of the rotation score in s_struct
  double gamma = 0.7;     // eq. (15): weight of s_struct against s_angle in s_deg
  double epsilon = 1e-6;  // eq. (10): floor of lambda_min (absolute, in the units of H)
  ScoreMapping mapping = ScoreMapping::kLogObservability;
  double log_decades = 2.0;  // kLogObservability only: decades of kappa per factor of 1/e
};

// Throws DegeneracyError naming the field if a parameter is out of range.
void Validate(const DegeneracyParams& params);

// Conditioning of one symmetric positive semi-definite 3x3 block (eq. 10). Its singular values
// are computed as the magnitudes of its eigenvalues (equal to the SVD's for a symmetric block).
struct BlockConditioning {
  double kappa = 1.0;  // lambda_max / max(lambda_min, epsilon); +inf for a block with no
                       // information at all (lambda_max < epsilon), see AnalyzeBlock.
  Eigen::Vector3d singular_values = Eigen::Vector3d::Zero();  // descending
  // Unit singular vector of lambda_min: the least constrained direction of this block (a
  // translation direction for H_tt, a rotation axis in the body frame for H_rr). Its sign is
  // fixed so that its largest-magnitude component is positive, for reproducible output.
  Eigen::Vector3d weakest_direction = Eigen::Vector3d::UnitX();
};

// Eq. (10) on one block. A block whose largest singular value is below epsilon carries no
// constraint at all; the literal ratio would be 0/epsilon -> max(kappa, 1) = 1, i.e. "perfectly
// conditioned", so kappa is set to +inf there instead (the degenerate limit of every mapping).
// Throws DegeneracyError if the block has a non-finite entry.
BlockConditioning AnalyzeBlock(const Eigen::Matrix3d& block, double epsilon);

// Eq. (11) under the chosen mapping (see the header comment). kappa may be +inf.
double ConditionScore(double kappa, const DegeneracyParams& params);

// Eq. (14). Throws DegeneracyError if e_theta_bar is negative or not finite.
double AngleScore(double mean_angle_residual);

struct DegeneracyAssessment {
  BlockConditioning rotation;     // of H_rr
  BlockConditioning translation;  // of H_tt
  double s_r = 0.0;               // eq. (11)
  double s_t = 0.0;               // eq. (11)
  double s_struct = 0.0;          // eq. (12)
  // eq. (14); empty when no angle residual was used (the baseline mode), and then
  // s_deg = s_struct (eq. 15 with gamma = 1), since there is no angle evidence to fuse.
  std::optional<double> s_angle;
  double s_deg = 0.0;  // eq. (15)
  // ealio's uncertainty-aware reading of the same H (not in the paper): the standard deviation
  // of the pose error along its worst translation direction (m) and about its worst rotation
  // axis (rad), from the covariance H^-1 of the residuals' own noise model. Scale-aware where
  // kappa is not: a scan with one weaker but still metre-tight axis scores well, a really lost
  // one does not. +inf when H is singular.
  double sigma_translation = std::numeric_limits<double>::infinity();
  double sigma_rotation = std::numeric_limits<double>::infinity();
};

// The two standard deviations above from a symmetric 6x6 H in [dp, dtheta] order; +inf when
// H's smallest eigenvalue is below epsilon.
void PoseUncertainty(const Eigen::Matrix<double, 6, 6>& hessian, double epsilon,
                     double* sigma_translation, double* sigma_rotation);

// Eqs. (10)-(15) on the 6x6 tangent Hessian of the newest pose. Throws DegeneracyError if H is
// not finite or not symmetric, if e_theta_bar is invalid, or if params are out of range.
DegeneracyAssessment AssessDegeneracy(const Eigen::Matrix<double, 6, 6>& hessian,
                                      const std::optional<double>& mean_angle_residual,
                                      const DegeneracyParams& params = {});

}  // namespace ealio::degeneracy
