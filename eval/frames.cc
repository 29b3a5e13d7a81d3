#include "eval/frames.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "eval/eval_error.h"

namespace ealio::eval {

std::vector<StampedPose> ApplyBodyTransform(const std::vector<StampedPose>& traj,
                                            const Eigen::Isometry3d& T_est_ref) {
  const Eigen::Quaterniond q_est_ref(T_est_ref.rotation());
  std::vector<StampedPose> out;
  out.reserve(traj.size());
  for (const StampedPose& pose : traj) {
    StampedPose mapped;
    mapped.time = pose.time;
    // [R p] * [R_er t_er] = [R R_er, R t_er + p]
    mapped.p = pose.q.normalized() * T_est_ref.translation() + pose.p;
    mapped.q = (pose.q.normalized() * q_est_ref).normalized();
    out.push_back(mapped);
  }
  return out;
}

std::vector<double> ParseNumbers(const std::string& text, std::size_t count,
                                 const std::string& what) {
  std::string spaced = text;
  std::replace(spaced.begin(), spaced.end(), ',', ' ');
  std::istringstream is(spaced);
  std::vector<std::string> tokens;
  for (std::string token; is >> token;) tokens.push_back(token);
  if (tokens.size() != count) {
    throw EvalError(EvalErrorCode::kBadParameter,
                    what + " \"" + text + "\": expected " + std::to_string(count) + " numbers");
  }
  std::vector<double> v(count);
  for (std::size_t i = 0; i < count; ++i) {
    std::size_t used = 0;
    try {
      v[i] = std::stod(tokens[i], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tokens[i].size() || !std::isfinite(v[i])) {
      throw EvalError(EvalErrorCode::kBadParameter,
                      what + " \"" + text + "\": \"" + tokens[i] + "\" is not a finite number");
    }
  }
  return v;
}

Eigen::Vector3d ParseVector3(const std::string& text, const std::string& what) {
  const std::vector<double> v = ParseNumbers(text, 3, what);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

Eigen::Isometry3d ParseExtrinsic(const std::string& text) {
  const std::vector<double> v = ParseNumbers(text, 7, "extrinsic (x y z qx qy qz qw)");
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    throw EvalError(EvalErrorCode::kBadParameter,
                    "extrinsic \"" + text + "\": quaternion (qx qy qz qw) is not of unit norm");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

}  // namespace ealio::eval
