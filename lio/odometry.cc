#include "lio/odometry.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "degeneracy/degeneracy_score.h"
#include "lio/undistort.h"

namespace ealio::lio {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string AtTime(double t) {
  std::ostringstream ss;
  ss.precision(15);
  ss << "t=" << t << ": ";
  return ss.str();
}

// Scans wait for the IMU to cover them; this many waiting means the IMU stream is missing.
constexpr size_t kMaxWaitingScans = 50;
// Scans that enter the map whatever their solve, to start it.
constexpr int kBootstrapScans = 5;

}  // namespace

Odometry::Odometry(const OdometryParams& params)
    : params_(params),
      initializer_(params.init),
      preparation_(params.preprocess, params.normals, params.T_imu_lidar),
      estimator_(params),
      policy_(params.map_update),
      map_(params.map) {}

Odometry::~Odometry() = default;

std::vector<Estimate> Odometry::Poll() {
  std::vector<Estimate> out;
  out.swap(queue_);
  return out;
}

std::vector<std::string> Odometry::TakeWarnings() {
  std::vector<std::string> out;
  out.swap(pending_warnings_);
  return out;
}

void Odometry::Warn(std::string message) { pending_warnings_.push_back(std::move(message)); }

void Odometry::AddImu(const ImuSample& sample) {
  if (!sample.acc.allFinite() || !sample.gyro.allFinite() || !std::isfinite(sample.time)) {
    Warn(AtTime(sample.time) + "non-finite IMU sample dropped");
    return;
  }
  if (!imu_.empty() && sample.time <= imu_.back().time) {
    Warn(AtTime(sample.time) + "IMU time did not increase (previous " +
         std::to_string(imu_.back().time) + "); sample dropped");
    return;
  }
  imu_.push_back(sample);
  if (!estimator_.initialized()) {
    std::optional<ImuInitResult> init = initializer_.Add(sample);
    if (!init) return;
    estimator_.Initialize(init->state);
  }
  ProcessReady();
}

void Odometry::AddScan(const LidarScan& scan) {
  if (!std::isfinite(scan.time_end) || (last_scan_end_ && scan.time_end <= *last_scan_end_)) {
    Warn(AtTime(scan.time_end) + "LiDAR scan time did not increase; scan dropped");
    return;
  }
  last_scan_end_ = scan.time_end;
  scans_.push_back(scan);
  if (scans_.size() > kMaxWaitingScans) {
    Warn(AtTime(scans_.front().time_end) + "no IMU data covers this scan; scan dropped");
    scans_.pop_front();
  }
  ProcessReady();
}

void Odometry::ProcessReady() {
  while (estimator_.initialized() && !scans_.empty()) {
    const LidarScan& scan = scans_.front();
    if (scan.time_end <= estimator_.Latest().time) {  // before initialisation: not used
      scans_.pop_front();
      continue;
    }
    if (imu_.empty() || imu_.back().time < scan.time_end) return;  // wait for the IMU
    Estimate estimate = ProcessScan(scan);
    scans_.pop_front();
    Emit(std::move(estimate));
  }
}

void Odometry::Emit(Estimate estimate) {
  if (callback_) {
    callback_(estimate);
  } else {
    queue_.push_back(std::move(estimate));
  }
}

std::vector<ImuSample> Odometry::ImuCovering(double t0, double t1,
                                             std::vector<std::string>* warnings) {
  // Keep one sample at or before t0 so the interval is covered; older ones are done with.
  while (imu_.size() > 1 && imu_[1].time <= t0) imu_.pop_front();
  std::vector<ImuSample> out;
  for (const ImuSample& s : imu_) {
    if (!out.empty() && s.time - out.back().time > params_.max_imu_gap) {
      std::ostringstream ss;
      ss << AtTime(out.back().time) << "IMU gap of " << s.time - out.back().time << " s (limit "
         << params_.max_imu_gap << " s), bridged by interpolation";
      warnings->push_back(ss.str());
    }
    out.push_back(s);
    if (s.time >= t1) break;
  }
  if (out.front().time > t0) {  // the first samples after initialisation: hold the first one
    ImuSample first = out.front();
    first.time = t0;
    out.insert(out.begin(), first);
  }
  return out;
}

Estimate Odometry::ProcessScan(const LidarScan& scan) {
  const auto t_start = Clock::now();
  Estimate e;
  e.time = scan.time_end;
  e.warnings = TakeWarnings();
  e.points_raw = static_cast<int>(scan.points.size());

  auto t0 = Clock::now();
  const NavState latest = estimator_.Latest();
  const ImuPropagation motion(latest, ImuCovering(latest.time, scan.time_end, &e.warnings),
                              scan.time_end, params_.imu);
  const std::vector<Eigen::Vector3d> points = UndistortScan(scan, motion, params_.T_imu_lidar);
  e.timings.undistort = MsSince(t0);

  t0 = Clock::now();
  const PreparedScan prepared =
      preparation_.Prepare(scan.time_end, points, params_.estimator.mode != Mode::kBaseline);
  e.timings.preprocess = MsSince(t0);
  e.points_filtered = prepared.stats.filtered;
  e.points_downsampled = prepared.stats.downsampled;
  e.stable_normals = prepared.stable_normals;
  if (prepared.stats.non_finite > 0) {
    e.warnings.push_back(AtTime(scan.time_end) + std::to_string(prepared.stats.non_finite) +
                         " non-finite points dropped");
  }

  const SolveReport report =
      estimator_.AddScan(motion.preintegration(), motion.end(), prepared.body, map_);
  e.state = estimator_.Latest();
  e.lidar_used = report.lidar_used;
  e.gicp = report.gicp;
  e.point_to_plane = report.point_to_plane;
  e.angle = report.angle;
  e.solver_iterations = report.iterations;
  e.solver_ok = report.solver_ok;
  e.timings.associate = report.associate_ms;
  e.timings.solve = report.solve_ms;
  e.timings.marginalize = report.marginalize_ms;
  if (!report.solver_ok)
    e.warnings.push_back(AtTime(e.time) + "solver failed; IMU prediction kept");
  if (!report.lidar_used && !map_.empty()) {
    e.warnings.push_back(AtTime(e.time) + "too few LiDAR correspondences; IMU prediction only");
  }

  t0 = Clock::now();
  if (report.lidar_used) {
    e.degeneracy.assessment = degeneracy::AssessDegeneracy(
        report.hessian.hessian, report.hessian.mean_angle_residual, params_.degeneracy);
    e.has_degeneracy = true;
  }
  e.timings.degeneracy = MsSince(t0) + report.hessian_ms;

  t0 = Clock::now();
  // An IMU-only scan is not trusted to extend a grown map; the first scans build it (one
  // downsampled scan holds too few points per voxel for planes and covariances).
  if (report.lidar_used || bootstrap_scans_ < kBootstrapScans) {
    UpdateMap(prepared.body.points, &e);
    ++bootstrap_scans_;
  }
  e.map_voxels = map_.size();
  e.timings.map = MsSince(t0);
  e.timings.total = MsSince(t_start);
  return e;
}

void Odometry::UpdateMap(const std::vector<Eigen::Vector3d>& points_body, Estimate* e) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = e->state.q_world_imu.toRotationMatrix();
  T.translation() = e->state.p_world_imu;
  std::vector<Eigen::Vector3d> points_world;
  points_world.reserve(points_body.size());
  for (const Eigen::Vector3d& p : points_body) points_world.push_back(T * p);

  const bool aware =
      e->has_degeneracy && params_.map_update.mode == degeneracy::MapUpdateMode::kDegeneracyAware;
  mapping::InsertStats stats;
  if (!aware) {
    stats = map_.Insert(points_world);
  } else {
    const double s_deg = e->degeneracy.assessment.s_deg;
    const bool accepted = policy_.FrameAccepted(s_deg);
    const bool forced = !accepted && params_.max_consecutive_gated > 0 &&
                        consecutive_gated_ >= params_.max_consecutive_gated;
    e->degeneracy.gated = !accepted && !forced;
    e->forced_insert = forced;
    consecutive_gated_ = accepted || forced ? 0 : consecutive_gated_ + 1;
    if (e->degeneracy.gated) return;
    // A forced scan enters as the policy's new voxels would, at its own (low) confidence.
    const double score = forced ? params_.map_update.tau_global : s_deg;
    stats = map_.Insert(points_world, [&](const mapping::Voxel* v) {
      const auto verdict =
          policy_.Decide(v ? std::optional<double>(v->confidence) : std::nullopt, score);
      mapping::VoxelDecision d;
      d.action = verdict.action == degeneracy::VoxelVerdict::Action::kInsert
                     ? mapping::VoxelDecision::Action::kInsert
                     : mapping::VoxelDecision::Action::kRefuse;
      d.confidence = verdict.confidence;
      return d;
    });
  }
  e->inserted = stats.points_added > 0;
  e->degeneracy.voxels_created = stats.created;
  e->degeneracy.voxels_updated = stats.updated;
  e->degeneracy.voxels_replaced = stats.replaced;
  e->degeneracy.voxels_refused = stats.refused;
}

}  // namespace ealio::lio
