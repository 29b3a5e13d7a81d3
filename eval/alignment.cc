#include "eval/alignment.h"

#include <Eigen/SVD>

#include "eval/eval_error.h"

namespace ealio::eval {
namespace {

Eigen::Matrix3Xd Positions(const std::vector<StampedPose>& poses) {
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(poses.size()));
  for (std::size_t i = 0; i < poses.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = poses[i].p;
  return out;
}

}  // namespace

AlignMode ParseAlignMode(const std::string& name) {
  if (name == "none") return AlignMode::kNone;
  if (name == "origin") return AlignMode::kOrigin;
  if (name == "se3") return AlignMode::kSe3;
  if (name == "sim3") return AlignMode::kSim3;
  throw EvalError(EvalErrorCode::kBadParameter,
                  "unknown alignment \"" + name + "\" (expected se3, sim3, origin or none)");
}

const char* ToString(AlignMode mode) {
  switch (mode) {
    case AlignMode::kNone:
      return "none";
    case AlignMode::kOrigin:
      return "origin";
    case AlignMode::kSe3:
      return "se3";
    case AlignMode::kSim3:
      return "sim3";
  }
  return "unknown";
}

Sim3 Umeyama(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, bool with_scale) {
  const Eigen::Index n = src.cols();
  if (n != dst.cols() || n < 3) {
    throw EvalError(EvalErrorCode::kDegenerate,
                    "Umeyama alignment needs at least 3 matched positions, got " +
                        std::to_string(std::min(n, dst.cols())));
  }
  const Eigen::Vector3d mean_src = src.rowwise().mean();
  const Eigen::Vector3d mean_dst = dst.rowwise().mean();
  const Eigen::Matrix3Xd src_c = src.colwise() - mean_src;
  const Eigen::Matrix3Xd dst_c = dst.colwise() - mean_dst;
  // Umeyama eq. (38): the cross-covariance Sigma_xy = 1/n sum (dst - mu_dst)(src - mu_src)^T.
  const Eigen::Matrix3d cov = dst_c * src_c.transpose() / static_cast<double>(n);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  if (!(d(1) > 1e-12 * std::max(d(0), 1e-300))) {
    throw EvalError(EvalErrorCode::kDegenerate,
                    "Umeyama alignment: the matched positions are collinear or coincident, so "
                    "the rotation is not determined");
  }
  // Eq. (39)-(40): S = diag(1, 1, -1) when U and V have opposite handedness (a reflection).
  Eigen::Vector3d S(1.0, 1.0, 1.0);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2) = -1.0;
  Sim3 T;
  T.R = svd.matrixU() * S.asDiagonal() * svd.matrixV().transpose();
  if (with_scale) {
    // Eq. (42): c = tr(D S) / sigma_x^2, sigma_x^2 = 1/n sum |src - mu_src|^2.
    const double var_src = src_c.squaredNorm() / static_cast<double>(n);
    T.s = d.dot(S) / var_src;
  }
  T.t = mean_dst - T.s * T.R * mean_src;  // eq. (41)
  return T;
}

Sim3 ComputeAlignment(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref,
                      AlignMode mode) {
  if (est.size() != ref.size() || est.empty()) {
    throw EvalError(EvalErrorCode::kEmptyTrajectory,
                    "alignment needs two associated, non-empty trajectories of equal length");
  }
  switch (mode) {
    case AlignMode::kNone:
      return Sim3{};
    case AlignMode::kOrigin: {
      // T = T_ref0 * T_est0^-1, so that T * T_est0 = T_ref0.
      Sim3 T;
      const Eigen::Matrix3d R_est0 = est.front().q.normalized().toRotationMatrix();
      const Eigen::Matrix3d R_ref0 = ref.front().q.normalized().toRotationMatrix();
      T.R = R_ref0 * R_est0.transpose();
      T.t = ref.front().p - T.R * est.front().p;
      return T;
    }
    case AlignMode::kSe3:
      return Umeyama(Positions(est), Positions(ref), false);
    case AlignMode::kSim3:
      return Umeyama(Positions(est), Positions(ref), true);
  }
  return Sim3{};
}

std::vector<StampedPose> ApplyAlignment(const Sim3& T, const std::vector<StampedPose>& traj) {
  const Eigen::Quaterniond q_align(T.R);
  std::vector<StampedPose> out;
  out.reserve(traj.size());
  for (const StampedPose& pose : traj) {
    StampedPose moved;
    moved.time = pose.time;
    moved.p = T * pose.p;
    moved.q = (q_align * pose.q.normalized()).normalized();
    out.push_back(moved);
  }
  return out;
}

}  // namespace ealio::eval
