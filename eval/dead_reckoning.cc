#include "eval/dead_reckoning.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include <Eigen/Geometry>

#include "eval/eval_error.h"
#include "eval/pose_track.h"
#include "eval/validate.h"

namespace ealio::eval {
namespace {

void CheckImuStamps(const std::vector<ImuSample>& imu) {
  for (std::size_t k = 0; k < imu.size(); ++k) {
    const double t = imu[k].time;
    if (!std::isfinite(t) || (k > 0 && !(t > imu[k - 1].time))) {
      throw EvalError(EvalErrorCode::kBadTimestamps,
                      "IMU: stamp " + std::to_string(k) + " is not finite or not increasing");
    }
  }
}

void CheckFinite(const Eigen::Vector3d& v, const std::string& what) {
  if (!v.allFinite()) throw EvalError(EvalErrorCode::kBadParameter, what + " is not finite");
}

void CheckInputs(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& reference,
                 const DeadReckoningParams& params) {
  if (imu.empty()) throw EvalError(EvalErrorCode::kEmptyTrajectory, "no IMU samples");
  if (reference.size() < 2) {
    throw EvalError(EvalErrorCode::kEmptyTrajectory, "the reference has fewer than two poses");
  }
  CheckImuStamps(imu);
  ValidateTrajectory(reference, "reference");
  CheckFinite(params.bias_acc_start, "the start bias");
  if (params.bias_acc_end) CheckFinite(*params.bias_acc_end, "the end bias");
  CheckFinite(params.gravity, "the gravity");
  if (params.axis && !(params.axis->allFinite() && params.axis->norm() > 0.0)) {
    throw EvalError(EvalErrorCode::kBadParameter, "the axis must be finite and non-zero");
  }
  if (!(params.static_bias_seconds >= 0.0)) {
    throw EvalError(EvalErrorCode::kBadParameter, "static_bias_seconds must be >= 0");
  }
  if (imu.back().time < reference.front().time || imu.front().time > reference.back().time) {
    throw EvalError(EvalErrorCode::kBadParameter,
                    "the IMU samples do not overlap the reference in time");
  }
}

// The specific force mapped to a world acceleration, bias and gravity removed.
Eigen::Vector3d WorldAcceleration(const ImuSample& s, const Eigen::Quaterniond& q_world_imu,
                                  const Eigen::Vector3d& bias, const Eigen::Vector3d& gravity) {
  return q_world_imu * (s.acc - bias) + gravity;
}

// The bias a static start of `seconds` gives with the reference's attitude.
Eigen::Vector3d StaticBias(const std::vector<ImuSample>& imu,
                           const std::vector<StampedPose>& reference,
                           const DeadReckoningParams& params) {
  const double t0 = reference.front().time;
  PoseTrack cursor(reference);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const ImuSample& s : imu) {
    if (s.time < t0) continue;
    if (s.time > std::min(t0 + params.static_bias_seconds, reference.back().time)) break;
    sum += s.acc + cursor.At(s.time).q.conjugate() * params.gravity;
    ++n;
  }
  if (n == 0) {
    throw EvalError(EvalErrorCode::kBadParameter,
                    "no IMU sample in the static_bias_seconds at the reference's start");
  }
  return sum / n;
}

struct PositionAt {
  double time;
  Eigen::Vector3d p;
};

// Dead-reckoned positions at the IMU samples inside the reference's span.
std::vector<PositionAt> IntegrateImu(const std::vector<ImuSample>& imu,
                                     const std::vector<StampedPose>& reference,
                                     const DeadReckoningParams& params) {
  const double t0 = reference.front().time;
  const double t1 = reference.back().time;
  const Eigen::Vector3d bias_end = params.bias_acc_end.value_or(params.bias_acc_start);
  auto bias_at = [&](double t) {
    return params.bias_acc_start + (t - t0) / (t1 - t0) * (bias_end - params.bias_acc_start);
  };
  PoseTrack cursor(reference);
  std::vector<PositionAt> out;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_prev = Eigen::Vector3d::Zero();
  for (const ImuSample& s : imu) {
    if (s.time < t0) continue;
    if (s.time > t1) break;
    const StampedPose pose = cursor.At(s.time);
    const Eigen::Vector3d a = WorldAcceleration(s, pose.q, bias_at(s.time), params.gravity);
    if (out.empty()) {
      out.push_back({s.time, pose.p});
      v = cursor.SegmentVelocity();
    } else {
      const double dt = s.time - out.back().time;
      const Eigen::Vector3d a_mean = 0.5 * (a_prev + a);
      out.push_back({s.time, out.back().p + v * dt + 0.5 * a_mean * dt * dt});
      v += a_mean * dt;
    }
    a_prev = a;
  }
  return out;
}

}  // namespace

std::vector<StampedPose> DeadReckon(const std::vector<ImuSample>& imu,
                                    const std::vector<StampedPose>& reference,
                                    const DeadReckoningParams& params) {
  CheckInputs(imu, reference, params);
  DeadReckoningParams used = params;
  if (params.static_bias_seconds > 0.0) used.bias_acc_start = StaticBias(imu, reference, params);
  const std::vector<PositionAt> track = IntegrateImu(imu, reference, used);
  if (track.empty()) {
    throw EvalError(EvalErrorCode::kBadParameter,
                    "no IMU sample lies inside the reference's time span");
  }
  const std::optional<Eigen::Vector3d> axis =
      params.axis ? std::optional<Eigen::Vector3d>(params.axis->normalized()) : std::nullopt;
  std::vector<StampedPose> out;
  std::size_t k = 0;
  for (const StampedPose& ref : reference) {
    if (ref.time < track.front().time) continue;
    if (ref.time > track.back().time) break;
    while (k + 2 < track.size() && track[k + 1].time <= ref.time) ++k;
    const PositionAt& a = track[k];
    const PositionAt& b = track[std::min(k + 1, track.size() - 1)];
    const double f = b.time > a.time ? (ref.time - a.time) / (b.time - a.time) : 0.0;
    const Eigen::Vector3d p = a.p + f * (b.p - a.p);
    StampedPose pose = ref;
    pose.p = axis ? Eigen::Vector3d(ref.p + *axis * axis->dot(p - ref.p)) : p;
    out.push_back(pose);
  }
  return out;
}

}  // namespace ealio::eval
