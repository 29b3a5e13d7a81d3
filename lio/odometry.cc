#include "lio/odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/parallel.h"
#include "degeneracy/degeneracy_score.h"
#include "lio/undistort.h"
#include "lio/zero_velocity.h"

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
      pool_(std::make_unique<ThreadPool>(ResolveThreadCount(params.threads))),
      initializer_(params.init),
      preparation_(params.preprocess, params.normals, params.T_imu_lidar, pool_.get()),
      estimator_(params, pool_.get()),
      guard_(params.guard),
      policy_(params.map_update),
      map_(MapParams(params)) {
  if (params.lidar_only.enabled && params.lidar_only.coarse_scale > 1.0) {
    coarse_ =
        std::make_unique<CoarseAlignment>(params, params.lidar_only.coarse_scale, pool_.get());
  }
}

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
  if (params_.lidar_only.enabled) return;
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
  saturated_imu_ += Saturated(sample);
  if (!estimator_.initialized()) {
    std::optional<ImuInitResult> init = initializer_.Add(sample);
    if (!init) return;
    estimator_.Initialize(init->state);
    init_bias_gyro_ = init->state.bias_gyro;
  }
  ProcessReady();
}

bool Odometry::Saturated(const ImuSample& s) const {
  // Within 0.1% of the range: the sensor clips there, so the true value is at least that.
  const double a = params_.imu_acc_range * 0.999, g = params_.imu_gyro_range * 0.999;
  return (a > 0 && s.acc.cwiseAbs().maxCoeff() >= a) ||
         (g > 0 && s.gyro.cwiseAbs().maxCoeff() >= g);
}

void Odometry::CountClockMismatch(double scan_time, double imu_time) {
  if (clock_mismatch_scans_++ == 0) {
    std::ostringstream ss;
    ss << AtTime(scan_time) << "LiDAR stamp is " << scan_time - imu_time
       << " s from the IMU's (limit " << params_.guard.max_clock_offset
       << " s): the IMU stream stopped or the clocks disagree; scans dropped until they match";
    Warn(ss.str());
  }
  if (clock_mismatch_scans_ >= params_.guard.max_clock_mismatch_scans) {
    std::ostringstream ss;
    ss << AtTime(scan_time) << clock_mismatch_scans_
       << " consecutive LiDAR scans without IMU data at their time (offset " << scan_time - imu_time
       << " s): the IMU stream stopped or the clocks disagree; check the recording";
    throw OdometryError(ss.str());
  }
}

void Odometry::AddScan(const LidarScan& scan) {
  if (!std::isfinite(scan.time_end) || (last_scan_end_ && scan.time_end <= *last_scan_end_)) {
    Warn(AtTime(scan.time_end) + "LiDAR scan time did not increase; scan dropped");
    return;
  }
  last_scan_end_ = scan.time_end;
  if (params_.lidar_only.enabled) {
    Emit(ProcessLidarOnlyScan(scan));
    return;
  }
  if (estimator_.initialized() && !imu_.empty() &&
      scan.time_end - imu_.back().time > params_.guard.max_clock_offset) {
    CountClockMismatch(scan.time_end, imu_.back().time);
    return;
  }
  DropScansBeforeInitialisation();
  scans_.push_back(scan);
  if (scans_.size() > kMaxWaitingScans) {
    Warn(AtTime(scans_.front().time_end) + "no IMU data covers this scan; scan dropped");
    scans_.pop_front();
  }
  ProcessReady();
}

void Odometry::DropScansBeforeInitialisation() {
  // While the still start is averaged (up to init.max_duration) scans queue; those older than
  // the IMU's newest sample by more than the initialiser can reach back (one onset chunk and
  // margin) will end before the initial state and are not used. Without this a long still
  // start would overflow the queue and be reported as missing IMU data.
  constexpr double kInitLookback = 1.0;  // s
  if (estimator_.initialized() || imu_.empty()) return;
  while (!scans_.empty() && scans_.front().time_end < imu_.back().time - kInitLookback) {
    scans_.pop_front();
  }
}

void Odometry::ProcessReady() {
  while (estimator_.initialized() && !scans_.empty()) {
    const LidarScan& scan = scans_.front();
    if (scan.time_end <= estimator_.Latest().time) {  // before initialisation: not used
      if (estimator_.Latest().time - scan.time_end > params_.guard.max_clock_offset) {
        CountClockMismatch(scan.time_end, estimator_.Latest().time);
      }
      scans_.pop_front();
      continue;
    }
    if (imu_.empty() || imu_.back().time < scan.time_end) return;  // wait for the IMU
    RestartAfterImuGap(scan);
    if (scan.time_end <= estimator_.Latest().time) {
      Warn(AtTime(scan.time_end) + "scan inside an IMU gap; dropped");
      scans_.pop_front();
      continue;
    }
    clock_mismatch_scans_ = 0;
    Estimate estimate = ProcessScan(scan);
    scans_.pop_front();
    Emit(std::move(estimate));
  }
}

void Odometry::ReportDataProblems(const LidarScan& scan, double previous_time,
                                  std::vector<std::string>* warnings) {
  std::ostringstream ss;
  if (scan.time_end - previous_time > params_.guard.max_lidar_gap) {
    ss << AtTime(scan.time_end) << "no LiDAR data for " << scan.time_end - previous_time
       << " s; the IMU bridged the gap";
    warnings->push_back(ss.str());
    ss.str("");
  }
  if (saturated_imu_ > 0) {
    ss << AtTime(scan.time_end) << saturated_imu_
       << " IMU samples at the sensor's range (saturated): the motion is underestimated";
    warnings->push_back(ss.str());
    ss.str("");
    saturated_imu_ = 0;
  }
  if (static_cast<int>(scan.points.size()) < params_.estimator.min_correspondences) {
    ss << AtTime(scan.time_end) << "scan has " << scan.points.size()
       << " points; too few to register";
    warnings->push_back(ss.str());
  }
}

void Odometry::RestartAfterImuGap(const LidarScan& scan) {
  if (!params_.guard.enabled) return;
  const NavState before = estimator_.Latest();
  for (size_t i = 1; i < imu_.size() && imu_[i - 1].time < scan.time_end; ++i) {
    const double gap = imu_[i].time - imu_[i - 1].time;
    if (imu_[i].time <= before.time || gap <= params_.guard.reset_imu_gap) continue;
    std::ostringstream ss;
    ss << "IMU gap of " << gap << " s (restart limit " << params_.guard.reset_imu_gap << " s)";
    Restart(AcrossGap(before, imu_[i].time), DivergenceReason::kImuGap, ss.str());
    return;
  }
}

NavState Odometry::AcrossGap(const NavState& before, double t_after) const {
  // Integrating the interpolation of the gap's two samples would double-count whatever
  // acceleration they caught; a platform keeps its heading and speed better than that, for a
  // while: past kMaxExtrapolation its path is unknown, and carrying the velocity on across a
  // paused recording (minutes, a day) would move the trajectory by kilometres.
  constexpr double kMaxExtrapolation = 10.0;  // s
  NavState s = before;
  s.time = t_after;
  s.p_world_imu += before.v_world * std::min(t_after - before.time, kMaxExtrapolation);
  return s;
}

NavState Odometry::FallbackState(const NavState& predicted, const NavState& previous) const {
  if (!guard_.CheckBounds(predicted).diverged()) return predicted;
  // The prediction itself is out of bounds (the velocity or a bias ran away before the
  // solve could notice): restart at rest from the last trusted pose, biases as initialised.
  NavState s = previous;
  s.time = predicted.time;
  s.v_world.setZero();
  s.bias_acc.setZero();
  s.bias_gyro = init_bias_gyro_;
  return s;
}

void Odometry::GuardScan(const NavState& predicted, const NavState& previous, SolveReport* report,
                         Estimate* e) {
  const GuardVerdict verdict = guard_.Check(predicted, e->state, report->solver_ok);
  if (verdict.diverged()) {
    Restart(FallbackState(predicted, previous), verdict.reason, verdict.detail);
  } else if (LidarLost(report->lidar_used, e->state)) {
    // Back to where the LiDAR last agreed, carried on at its velocity; the attitude from
    // the gyroscope, which does not drift like the position.
    NavState s = AcrossGap(*last_lidar_state_, e->time);
    s.q_world_imu = e->state.q_world_imu;
    Restart(s, DivergenceReason::kLidarLost,
            std::to_string(lidar_lost_scans_) + " scans without LiDAR correspondences");
  } else {
    return;
  }
  for (std::string& w : TakeWarnings()) e->warnings.push_back(std::move(w));
  e->state = estimator_.Latest();
  e->lidar_used = false;
  report->lidar_used = false;  // the rejected solve says nothing about the geometry
}

bool Odometry::LidarLost(bool lidar_used, const NavState& state) {
  if (lidar_used) {
    lidar_lost_scans_ = 0;
    last_lidar_state_ = state;
    return false;
  }
  return !map_.empty() && ++lidar_lost_scans_ >= params_.guard.max_lidar_lost_scans &&
         last_lidar_state_ && params_.guard.enabled;
}

void Odometry::Restart(const NavState& state, DivergenceReason reason, const std::string& detail) {
  Warn(AtTime(state.time) + "divergence guard: " + detail +
       "; map cleared, odometry restarted from the last trusted state");
  map_.Clear();
  estimator_.Restart(state, params_.guard.reset_velocity_sigma);
  guard_.Reset();
  bootstrap_scans_ = 0;
  start_scans_ = kBootstrapScans;  // a restart's start scans are registered: its velocity is unsure
  consecutive_gated_ = 0;
  lidar_lost_scans_ = 0;
  last_lidar_state_.reset();
  imu_weak_directions_.clear();
  pending_reset_ = reason;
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

Estimate Odometry::StartEstimate(const LidarScan& scan) {
  Estimate e;
  e.time = scan.time_end;
  e.warnings = TakeWarnings();
  e.points_raw = static_cast<int>(scan.points.size());
  return e;
}

PreparedScan Odometry::Prepare(double time, const std::vector<Eigen::Vector3d>& points,
                               Estimate* e) {
  const auto t0 = Clock::now();
  PreparedScan prepared =
      preparation_.Prepare(time, points, params_.estimator.mode != Mode::kBaseline);
  e->timings.preprocess = MsSince(t0);
  e->points_filtered = prepared.stats.filtered;
  e->points_downsampled = prepared.stats.downsampled;
  e->stable_normals = prepared.stable_normals;
  if (prepared.stats.non_finite > 0) {
    e->warnings.push_back(AtTime(time) + std::to_string(prepared.stats.non_finite) +
                          " non-finite points dropped");
  }
  return prepared;
}

namespace {

// The solve's counts and times, as the estimate reports them.
void CopySolveReport(const SolveReport& report, Estimate* e) {
  e->lidar_used = report.lidar_used;
  e->gicp = report.gicp;
  e->point_to_plane = report.point_to_plane;
  e->angle = report.angle;
  e->solver_iterations = report.iterations;
  e->solver_ok = report.solver_ok;
  e->noise_share = report.noise_share;
  e->timings.associate = report.associate_ms;
  e->timings.solve = report.solve_ms;
  e->timings.marginalize = report.marginalize_ms;
}

// The scan's points, every `stride`-th (preprocess.point_stride) and those smooth along their
// lines, moved to its end time by `motion` (the IMU's propagation, or the LiDAR-only
// constant velocity).
template <typename Motion>
std::vector<Eigen::Vector3d> UndistortedPoints(const LidarScan& scan, const Motion& motion,
                                               const mapping::PreprocessParams& preprocess,
                                               const Eigen::Isometry3d& T_imu_lidar,
                                               ThreadPool* pool) {
  const int stride = preprocess.point_stride;
  const LidarScan thinned = stride > 1 ? ThinScan(scan, stride) : LidarScan();
  const LidarScan& used = stride > 1 ? thinned : scan;
  std::vector<Eigen::Vector3d> points = UndistortScan(used, motion, T_imu_lidar, pool);
  if (preprocess.max_line_jitter > 0.0) {
    mapping::DropRoughAlongLines(used, preprocess.max_line_jitter, &points);
  }
  return points;
}

// The scan's points in the world frame at the pose T_world_body.
std::vector<Eigen::Vector3d> WorldPoints(const BodyScan& body, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  std::vector<Eigen::Vector3d> points_world;
  points_world.reserve(body.points.size());
  for (const Eigen::Vector3d& p : body.points) points_world.push_back(R * p + T.translation());
  return points_world;
}

}  // namespace

Estimate Odometry::ProcessScan(const LidarScan& scan) {
  const auto t_start = Clock::now();
  Estimate e = StartEstimate(scan);

  auto t0 = Clock::now();
  const NavState latest = estimator_.Latest();
  ReportDataProblems(scan, latest.time, &e.warnings);
  const std::vector<ImuSample> imu = ImuCovering(latest.time, scan.time_end, &e.warnings);
  const ImuPropagation motion(latest, imu, scan.time_end, params_.imu, estimator_.Gravity(),
                              ImuTrustShape(latest));
  if (params_.zero_velocity.enabled) {
    e.still =
        TestStillness(imu, latest.time, scan.time_end,
                      RestReadingOf(motion.end(), estimator_.Gravity()), params_.zero_velocity)
            .still;
  }
  const std::vector<Eigen::Vector3d> points =
      UndistortedPoints(scan, motion, params_.preprocess, params_.T_imu_lidar, pool_.get());
  e.timings.undistort = MsSince(t0);
  const PreparedScan prepared = Prepare(scan.time_end, points, &e);

  const bool register_scan =
      params_.estimator.register_start_scans || start_scans_ >= kBootstrapScans;
  start_scans_ = std::min(start_scans_ + 1, kBootstrapScans);
  SolveReport report =
      estimator_.SolveScan(motion.preintegration(), motion.end(), prepared.body, map_, e.still,
                           register_scan, BiasHoldDirections(latest));
  e.weak_directions = static_cast<int>(report.weak_directions.size());
  e.state = estimator_.Latest();
  e.gravity_world = estimator_.Gravity();
  CopySolveReport(report, &e);
  if (!report.solver_ok)
    e.warnings.push_back(AtTime(e.time) + "solver failed; IMU prediction kept");
  // While the first scans build the map, a scan with too few matches is expected, not news.
  if (!report.lidar_used && !map_.empty() && bootstrap_scans_ >= kBootstrapScans) {
    e.warnings.push_back(AtTime(e.time) + "too few LiDAR correspondences; IMU prediction only");
  }
  GuardScan(motion.end(), latest, &report, &e);
  if (e.lidar_used) e.correction = (e.state.p_world_imu - motion.end().p_world_imu).norm();
  UpdateImuTrust(report);
  e.reset = pending_reset_;
  pending_reset_ = DivergenceReason::kNone;

  // The marginalisation reads and writes the window alone, the map update the map alone: on
  // two threads they overlap, with the same results in either order.
  // The caller takes the first task, the longer one, while a worker wakes for the second.
  double marginalize_ms = 0.0;
  ParallelFor(pool_.get(), 2, 1, [&](std::size_t task) {
    if (task == 0) {
      LayScan(report, register_scan, prepared.body, &e);
    } else {
      marginalize_ms = estimator_.Marginalize();
    }
  });
  e.timings.marginalize += marginalize_ms;
  e.timings.total = MsSince(t_start);
  return e;
}

void Odometry::LayScan(const SolveReport& report, bool registered_scan, const BodyScan& body,
                       Estimate* e) {
  const auto t0 = Clock::now();
  // A start scan the IMU alone carries is judged at its predicted pose, as a registered scan is
  // at its solved one.
  SolveReport at_prediction;
  if (!registered_scan && params_.estimator.assess_start_scans) {
    at_prediction = TermsAtPrediction(body, e->state);
  }
  const SolveReport& scored = report.lidar_used ? report : at_prediction;
  AssessAndUpdateMap(scored, report.lidar_used, body, MsSince(t0) + report.hessian_ms, e);
}

void Odometry::AssessAndUpdateMap(const SolveReport& scored, bool registered, const BodyScan& body,
                                  double hessian_ms, Estimate* e) {
  if (params_.keep_scan_points) e->points_imu = body.points;
  auto t0 = Clock::now();
  if (scored.lidar_used) {
    e->degeneracy.assessment = degeneracy::AssessDegeneracy(
        scored.hessian.hessian, scored.hessian.mean_angle_residual, params_.degeneracy);
    e->has_degeneracy = true;
  }
  e->timings.degeneracy = MsSince(t0) + hessian_ms;

  t0 = Clock::now();
  // An unregistered scan is not trusted to extend a grown map; the first scans build it (one
  // downsampled scan holds too few points per voxel for planes and covariances).
  if (registered || bootstrap_scans_ < kBootstrapScans) {
    UpdateMap(body, e);
    // A scan that added nothing (empty, or every point filtered) does not use up the
    // bootstrap: after a LiDAR-lost restart the map must be rebuilt once points return.
    bootstrap_scans_ += registered || e->inserted;
  }
  e->map_voxels = map_.size();
  e->timings.map = MsSince(t0);
}

Estimate Odometry::ProcessLidarOnlyScan(const LidarScan& scan) {
  const auto t_start = Clock::now();
  Estimate e = StartEstimate(scan);
  ReportDataProblems(scan, motion_model_.started() ? motion_model_.time() : scan.time_end,
                     &e.warnings);
  auto t0 = Clock::now();
  const std::vector<Eigen::Vector3d> points =
      UndistortedPoints(scan, motion_model_, params_.preprocess, params_.T_imu_lidar, pool_.get());
  e.timings.undistort = MsSince(t0);
  const PreparedScan prepared = Prepare(scan.time_end, points, &e);

  // The first scan's body frame is the world: without gravity there is no other to take.
  Eigen::Isometry3d T_world_body = motion_model_.Predict(scan.time_end);
  const std::unique_ptr<factors::PosePriorFactor> prior = MotionPrior(T_world_body, scan.time_end);
  t0 = Clock::now();
  const SolveReport report = RegisterLidarOnly(prepared.body, prior.get(), &T_world_body);
  CopySolveReport(report, &e);
  e.timings.solve = MsSince(t0);  // association and solve rounds together
  motion_model_.Add(scan.time_end, T_world_body);
  e.state.time = scan.time_end;
  e.state.q_world_imu = Eigen::Quaterniond(T_world_body.linear()).normalized();
  e.state.p_world_imu = T_world_body.translation();
  e.state.v_world = motion_model_.VelocityWorld();
  if (!report.solver_ok) e.warnings.push_back(AtTime(e.time) + "solver failed; prediction kept");
  if (!report.lidar_used && !map_.empty() && bootstrap_scans_ >= kBootstrapScans) {
    e.warnings.push_back(AtTime(e.time) +
                         "too few LiDAR correspondences; constant-velocity prediction only");
  }
  AssessAndUpdateMap(report, report.lidar_used, prepared.body, 0.0, &e);
  if (coarse_ && e.inserted) {
    const Eigen::Isometry3d T_world_body = MapPose(e.time, e.state);
    coarse_->Insert(WorldPoints(prepared.body, T_world_body),
                    T_world_body * prepared.body.sensor_origin);
  }
  e.timings.total = MsSince(t_start);
  return e;
}

SolveReport Odometry::RegisterFrom(const BodyScan& body, factors::PosePriorFactor* prior,
                                   Eigen::Isometry3d* T_world_body) const {
  const int rounds = params_.lidar_only.max_rounds;
  const Eigen::Isometry3d start = *T_world_body;
  if (coarse_) coarse_->Align(body, rounds, prior, T_world_body);
  SolveReport report = estimator_.RegisterAt(body, map_, rounds, T_world_body, prior);
  // What the map itself cannot confirm, the coarse level alone does not move.
  if (!report.lidar_used) *T_world_body = start;
  return report;
}

SolveReport Odometry::RegisterLidarOnly(const BodyScan& body, factors::PosePriorFactor* prior,
                                        Eigen::Isometry3d* T_world_body) {
  // The share of the scan's points that found a correspondence: a scan registered in a wrong
  // minimum matches markedly fewer than the scan before it.
  const auto fitness = [&](const SolveReport& r) {
    return r.lidar_used
               ? (r.gicp + r.point_to_plane) / (2.0 * std::max<size_t>(1, body.points.size()))
               : 0.0;
  };
  constexpr double kRetryBelow = 0.9;  // of the previous scan's fitness
  SolveReport report = RegisterFrom(body, prior, T_world_body);
  if (motion_model_.has_velocity() && fitness(report) < kRetryBelow * last_fitness_) {
    // A hand-held scanner stops and turns back within a scan interval at 2 Hz: the last pose,
    // not moved on, is the other guess.
    Eigen::Isometry3d from_last = motion_model_.pose();
    SolveReport other = RegisterFrom(body, prior, &from_last);
    if (fitness(other) > fitness(report)) {
      report = other;
      *T_world_body = from_last;
    }
  }
  last_fitness_ = fitness(report);
  return report;
}

std::unique_ptr<factors::PosePriorFactor> Odometry::MotionPrior(const Eigen::Isometry3d& predicted,
                                                                double time) const {
  if (!motion_model_.has_velocity()) return nullptr;  // the second scan: the motion is unknown
  // A floor keeps the prior finite for scans a few microseconds apart.
  const double dt2 = std::max(std::pow(time - motion_model_.time(), 2), 1e-6);
  const LidarOnlyParams& l = params_.lidar_only;
  return std::make_unique<factors::PosePriorFactor>(
      predicted.translation(), Eigen::Quaterniond(predicted.linear()), l.acceleration_sigma * dt2,
      l.angular_acceleration_sigma * dt2);
}

AccNoiseShape Odometry::ImuTrustShape(const NavState& start) const {
  AccNoiseShape shape;
  shape.scale = params_.imu_trust.weak_acc_noise_scale;
  const Eigen::Matrix3d R_imu_world = start.q_world_imu.toRotationMatrix().transpose();
  for (const Eigen::Vector3d& d : imu_weak_directions_) shape.directions.push_back(R_imu_world * d);
  return shape;
}

std::vector<Eigen::Vector3d> Odometry::BiasHoldDirections(const NavState& start) const {
  if (!(params_.imu_trust.bias_hold_sigma > 0.0)) return {};
  const Eigen::Matrix3d R_imu_world = start.q_world_imu.toRotationMatrix().transpose();
  std::vector<Eigen::Vector3d> body;
  for (const Eigen::Vector3d& d : imu_weak_directions_) body.push_back(R_imu_world * d);
  return body;
}

void Odometry::UpdateImuTrust(const SolveReport& report) {
  const ImuTrustParams& t = params_.imu_trust;
  if ((t.weak_acc_noise_scale == 1.0 && !(t.bias_hold_sigma > 0.0)) || !report.lidar_used) return;
  imu_weak_directions_ =
      WeakTranslationDirections(report.hessian.hessian.block<3, 3>(kPos, kPos),
                                imu_weak_directions_, params_.imu_trust.directions);
}

SolveReport Odometry::TermsAtPrediction(const BodyScan& body, const NavState& predicted) const {
  return estimator_.LidarTermsAt(body, map_, predicted.Pose());
}

int Odometry::WithholdDependentPoints(const BodyScan& body, const Eigen::Matrix3d& R,
                                      const std::vector<Eigen::Vector3d>& weak,
                                      std::vector<Eigen::Vector3d>* points_world) const {
  if (weak.empty()) return 0;
  std::vector<Eigen::Vector3d> normals_world;
  normals_world.reserve(body.normals.size());
  for (const Eigen::Vector3d& n : body.normals) normals_world.push_back(R * n);
  const std::vector<std::uint8_t> ok =
      policy_.InsertablePoints(normals_world, body.stable_normal, weak);
  size_t kept = 0;
  for (size_t i = 0; i < points_world->size(); ++i) {
    if (ok[i]) (*points_world)[kept++] = (*points_world)[i];
  }
  const int withheld = static_cast<int>(points_world->size() - kept);
  points_world->resize(kept);
  return withheld;
}

Eigen::Isometry3d Odometry::MapPose(double time, const NavState& state) {
  if (!map_poses_) return state.Pose();
  const std::optional<Eigen::Isometry3d> T_source_body = map_poses_(time);
  if (!T_source_body) throw OdometryError(AtTime(time) + "the map poses hold no pose at this scan");
  if (!T_world_source_) T_world_source_ = state.Pose() * T_source_body->inverse();
  return *T_world_source_ * *T_source_body;
}

bool Odometry::MayTradeViews(const Estimate& e) const {
  if (!e.has_degeneracy || e.degeneracy.gated) return false;
  const degeneracy::DegeneracyAssessment& a = e.degeneracy.assessment;
  return a.rotation.kappa < params_.trade_max_condition &&
         a.translation.kappa < params_.trade_max_condition;
}

void Odometry::UpdateMap(const BodyScan& body, Estimate* e) {
  const Eigen::Isometry3d T_world_body = MapPose(body.time, e->state);
  const Eigen::Matrix3d R = T_world_body.linear();
  std::vector<Eigen::Vector3d> points_world = WorldPoints(body, T_world_body);
  // Where the LiDAR measured from: the map keeps it for the plane fits' range-noise
  // correction, and lets full voxels trade far views for this scan's nearer ones only when
  // the scan is conditioned well in both blocks (MayTradeViews).
  const Eigen::Vector3d origin = T_world_body * body.sensor_origin;

  const bool aware = params_.map_update.mode == degeneracy::MapUpdateMode::kDegeneracyAware;
  mapping::InsertStats stats;
  if (!aware) {
    stats = map_.Insert(points_world, origin, mapping::RangeTrade::kRefused);
  } else {
    // A scan without an assessment (the bootstrap) or forced past the gate enters at the
    // lowest confidence the gate accepts: at 1.0 its voxels would be protected from every
    // later scan, and the map would freeze on its first, unregistered scans.
    double score = params_.map_update.tau_global;
    if (e->has_degeneracy) {
      const double s_deg = e->degeneracy.assessment.s_deg;
      const bool accepted = policy_.FrameAccepted(e->degeneracy.assessment);
      const bool forced = !accepted && params_.max_consecutive_gated > 0 &&
                          consecutive_gated_ >= params_.max_consecutive_gated;
      e->degeneracy.gated = !accepted && !forced;
      e->forced_insert = forced;
      consecutive_gated_ = accepted || forced ? 0 : consecutive_gated_ + 1;
      if (e->degeneracy.gated && !policy_.GatedScansFillUnmapped()) return;
      if (!forced) score = s_deg;
      e->degeneracy.points_withheld = WithholdDependentPoints(
          body, R, policy_.WeakDirections(e->degeneracy.assessment), &points_world);
    }
    const auto decide = [&](const mapping::Voxel* v) {
      const auto verdict =
          policy_.Decide(v ? std::optional<double>(v->confidence) : std::nullopt, score);
      mapping::VoxelDecision d;
      d.action = verdict.action == degeneracy::VoxelVerdict::Action::kInsert
                     ? mapping::VoxelDecision::Action::kInsert
                     : mapping::VoxelDecision::Action::kRefuse;
      d.confidence = verdict.confidence;
      return d;
    };
    stats = map_.Insert(
        points_world, origin, decide,
        MayTradeViews(*e) ? mapping::RangeTrade::kAllowed : mapping::RangeTrade::kRefused);
  }
  e->inserted = stats.points_added + stats.points_replacing > 0;
  e->degeneracy.voxels_created = stats.created;
  e->degeneracy.voxels_updated = stats.updated;
  e->degeneracy.voxels_replaced = stats.replaced;
  e->degeneracy.voxels_refused = stats.refused;
}

}  // namespace ealio::lio
