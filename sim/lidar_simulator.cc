#include "sim/lidar_simulator.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/constants.h"
#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

// The body pose at every point's own time, from exact poses every 20 us interpolated
// (linear position, slerp rotation): between knots the error is below a dt^2 / 8 ~ 1e-10 m
// and alpha dt^2 / 8 ~ 1e-9 rad, far under the range noise, at a tenth of the cost of
// evaluating the trajectory 24,000 times per frame.
class PoseCache {
 public:
  PoseCache(const Trajectory& trajectory, double t0, double t1) : t0_(t0) {
    const int n = static_cast<int>(std::ceil((t1 - t0) / kStep)) + 2;
    for (int k = 0; k < n; ++k) {
      const Eigen::Isometry3d T = trajectory.Pose(t0 + k * kStep);
      p_.push_back(T.translation());
      q_.emplace_back(T.linear());
    }
  }
  Eigen::Isometry3d At(double t) const {
    const double u = (t - t0_) / kStep;
    const int k = std::clamp(static_cast<int>(std::floor(u)), 0, static_cast<int>(p_.size()) - 2);
    const double f = u - k;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q_[k].slerp(f, q_[k + 1]).toRotationMatrix();
    T.translation() = p_[k] + f * (p_[k + 1] - p_[k]);
    return T;
  }

 private:
  static constexpr double kStep = 20e-6;
  double t0_;
  std::vector<Eigen::Vector3d> p_;
  std::vector<Eigen::Quaterniond> q_;
};

}  // namespace

LidarSimulator::LidarSimulator(const LidarModelParams& model, const Eigen::Isometry3d& T_body_lidar,
                               std::uint64_t seed)
    : model_(model), T_body_lidar_(T_body_lidar), seed_(seed), rng_(seed) {
  if (!(model.frame_rate > 0.0) || !(model.point_rate > 0.0) || model.lines < 1 ||
      model.lines > 255 || !(model.max_range > model.blind_range) || model.blind_range < 0.0 ||
      !(model.range_sigma >= 0.0) || !(model.range_at_10pct > 0.0)) {
    throw SimError("LiDAR " + model.name + ": invalid rates, lines or ranges");
  }
  cos_max_incidence_ = std::cos(DegToRad(model.max_incidence));
}

// Return model: the received power falls as reflectivity * cos(incidence) / range^2, so the
// range at which a surface is still detected scales with sqrt(reflectivity * cos); returns
// fade out over the last 20 % of that range, and grazing beams are lost altogether.
bool LidarSimulator::Detected(double range, double reflectivity, double cos_incidence) {
  const double u = rng_.Uniform();
  if (cos_incidence < cos_max_incidence_) return false;
  const double r_eff = std::min(
      model_.max_range, model_.range_at_10pct * std::sqrt(reflectivity * cos_incidence / 0.1));
  const double p = std::clamp((r_eff - range) / (0.2 * r_eff), 0.0, 1.0) * (1.0 - model_.dropout);
  return u < p;
}

LidarScan LidarSimulator::Scan(const Scene& scene, const Trajectory& trajectory, std::int64_t frame,
                               double time_offset) {
  LidarScan scan;
  scan.time_begin = time_offset + frame / model_.frame_rate;
  scan.time_end = time_offset + (frame + 1) / model_.frame_rate;
  const std::int64_t n = PointsPerFrame(model_);
  scan.points.reserve(static_cast<size_t>(n));
  const std::uint64_t key_base = MixBits(seed_) ^ (static_cast<std::uint64_t>(frame) << 32);
  PoseCache poses(trajectory, frame / model_.frame_rate, (frame + 1) / model_.frame_rate);
  for (std::int64_t i = 0; i < n; ++i) {
    const Beam beam = BeamOf(model_, frame, i);
    const Eigen::Isometry3d T_world_lidar = poses.At(beam.time) * T_body_lidar_;
    Ray ray;
    ray.origin = T_world_lidar.translation();
    ray.dir = T_world_lidar.linear() * beam.dir;
    RayHit hit;
    // Cast from just outside the housing: a surface in the blind zone occludes but is not
    // measured.
    if (!scene.Cast(ray, 0.02, model_.max_range, key_base + static_cast<std::uint64_t>(i), &hit)) {
      continue;
    }
    if (hit.range < model_.blind_range) continue;
    const double cos_inc = std::max(0.0, -hit.normal.dot(ray.dir));
    if (!Detected(hit.range, hit.reflectivity, cos_inc)) continue;
    const double range = hit.range + model_.range_sigma * rng_.Normal();
    if (range < model_.blind_range) continue;
    LidarPoint p;
    p.p_lidar = (beam.dir * range).cast<float>();
    p.time = time_offset + beam.time;
    // Livox reports a calibrated reflectivity 0..255; a Lambertian surface reads brighter
    // the more directly the beam meets it.
    p.intensity = static_cast<float>(
        std::clamp(std::round(255.0 * hit.reflectivity * (0.3 + 0.7 * cos_inc)), 0.0, 255.0));
    p.tag = model_.type == LidarType::kVlp16 ? 0 : 0x10;  // Livox: first return, no noise flag
    p.line = beam.line;
    scan.points.push_back(p);
  }
  return scan;
}

}  // namespace ealio::sim
