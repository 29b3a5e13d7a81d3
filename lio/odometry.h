// lio::Odometry, the public pipeline: feed it IMU samples and LiDAR scans in time order, get an
// Estimate per scan. No file I/O happens inside.
//
// Per scan (the paper's Fig. 2): IMU propagation and preintegration to the scan end, undistortion
// of every point to that time, downsampling with surface covariances and multi-radius normals,
// the sliding-window solve against the voxel map, the degeneracy assessment of the solved
// Hessian, and the (gated) map update.
#pragma once

#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/types.h"
#include "degeneracy/map_update_policy.h"
#include "degeneracy/scan_report.h"
#include "lio/coarse_alignment.h"
#include "lio/divergence_guard.h"
#include "lio/imu_initializer.h"
#include "lio/odometry_params.h"
#include "lio/scan_preparation.h"
#include "lio/sliding_window.h"
#include "mapping/voxel_map.h"

namespace ealio::lio {

// Milliseconds spent per stage of one scan.
struct StageTimings {
  double undistort = 0.0;
  double preprocess = 0.0;  // downsampling, covariances, normals
  double associate = 0.0;
  double solve = 0.0;
  double degeneracy = 0.0;  // Hessian extraction and scores
  double map = 0.0;
  double marginalize = 0.0;
  double total = 0.0;
};

struct Estimate {
  double time = 0.0;  // the scan's end time; the state is of the IMU frame at that time
  NavState state;
  bool lidar_used = false;  // false: IMU prediction only (empty map, too few matches)
  int points_raw = 0;
  int points_filtered = 0;
  int points_downsampled = 0;
  int stable_normals = 0;
  int gicp = 0;
  int point_to_plane = 0;
  int angle = 0;
  int solver_iterations = 0;
  bool solver_ok = true;
  bool still = false;       // the IMU showed the platform at rest: a zero-velocity update
  int weak_directions = 0;  // translation directions masked out of the LiDAR residuals
  // How far the solve moved the position from the IMU's prediction (m); 0 for a scan the
  // LiDAR did not correct.
  double correction = 0.0;
  // Along the translation direction the LiDAR constrains least, the share of its information
  // that its plane fits' range noise alone would give (SolveReport::noise_share); NaN where
  // unknown.
  double noise_share = std::numeric_limits<double>::quiet_NaN();
  // The world gravity the IMU is integrated under (estimator.estimate_gravity tilts it).
  Eigen::Vector3d gravity_world = Eigen::Vector3d::Zero();
  bool has_degeneracy = false;  // the report below is meaningful
  degeneracy::ScanDegeneracyReport degeneracy;
  bool inserted = false;       // the scan changed the map
  bool forced_insert = false;  // inserted despite the gate (max_consecutive_gated)
  std::size_t map_voxels = 0;
  StageTimings timings;
  std::vector<std::string> warnings;  // what went wrong with this scan's data, with times
  // With keep_scan_points: the downsampled points the scan was registered with, in the IMU
  // frame at `time` (state's T_world_imu puts them in the world).
  std::vector<Eigen::Vector3d> points_imu;
  // Set when the divergence guard rejected the solve (or an IMU gap could not be bridged):
  // the state is the restart from the last trusted one and the map was cleared.
  DivergenceReason reset = DivergenceReason::kNone;
};

// A condition the odometry cannot continue from (the message says which and when).
class OdometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Odometry {
 public:
  using Callback = std::function<void(const Estimate&)>;

  // Throws std::invalid_argument (or a module's error) for parameters out of range.
  explicit Odometry(const OdometryParams& params);
  ~Odometry();

  // Estimates go to the callback if one is set, else they queue for Poll().
  void SetCallback(Callback callback) { callback_ = std::move(callback); }
  // The body (IMU) pose at a time in the source's own world frame; nullopt where it has none.
  using PoseSource = std::function<std::optional<Eigen::Isometry3d>(double time)>;
  // Lays the map at the poses `source` gives instead of at the estimates: it separates what
  // the registration does from what the map it lays does (with the ground truth), or maps
  // with poses known from elsewhere. The source's world is tied to the estimator's at the
  // first scan laid; the registration, the gate and the estimates are computed as always. A
  // scan the source has no pose for throws OdometryError.
  void SetMapPoses(PoseSource source) { map_poses_ = std::move(source); }
  std::vector<Estimate> Poll();

  // Measurements in time order per sensor. Out-of-order or non-finite samples are dropped
  // with a warning. Processing happens as soon as the IMU covers a scan; with
  // lidar_only.enabled every scan is processed as it arrives and IMU samples are ignored. Throws
  // OdometryError when the LiDAR and IMU clocks stay apart (guard.max_clock_offset) and
  // std::runtime_error when the initial IMU data contradicts the configured units.
  void AddImu(const ImuSample& sample);
  void AddScan(const LidarScan& scan);

  bool initialized() const { return estimator_.initialized() || motion_model_.started(); }
  // States the sliding window carries between scans (at most estimator.window_size).
  int window_states() const { return estimator_.window_states(); }
  const mapping::VoxelMap& map() const { return map_; }
  const OdometryParams& params() const { return params_; }
  // Warnings not tied to an estimate (before initialisation), oldest first; cleared on read.
  std::vector<std::string> TakeWarnings();

 private:
  void ProcessReady();
  void DropScansBeforeInitialisation();
  Estimate ProcessScan(const LidarScan& scan);
  // The same without an IMU: the constant-velocity model predicts, moves the points and sets
  // the motion prior of a LiDAR-only registration; the stages after the solve are shared.
  Estimate ProcessLidarOnlyScan(const LidarScan& scan);
  // An estimate of `scan` before any stage: its time, pending warnings and raw point count.
  Estimate StartEstimate(const LidarScan& scan);
  // Downsampling, covariances and normals of the undistorted points (LiDAR frame at the end).
  PreparedScan Prepare(double time, const std::vector<Eigen::Vector3d>& points, Estimate* e);
  // The LiDAR-only registration from the predicted *T_world_body; when markedly less of the
  // scan agrees with the result than with the scan before, also from the last pose, keeping
  // the better.
  SolveReport RegisterLidarOnly(const BodyScan& body, factors::PosePriorFactor* prior,
                                Eigen::Isometry3d* T_world_body);
  // One registration from *T_world_body: against the coarse map first, then the map.
  SolveReport RegisterFrom(const BodyScan& body, factors::PosePriorFactor* prior,
                           Eigen::Isometry3d* T_world_body) const;
  // The prior on the scan's predicted pose (null until the model has a velocity).
  std::unique_ptr<factors::PosePriorFactor> MotionPrior(const Eigen::Isometry3d& predicted,
                                                        double time) const;
  // The scan's degeneracy assessment and map update after its solve (`report`); a start scan
  // the IMU carried (`registered_scan` false) is assessed at its pose from a fresh association.
  void LayScan(const SolveReport& report, bool registered_scan, const BodyScan& body, Estimate* e);
  // After the solve: the degeneracy assessment of `scored`'s terms and the (gated) map update,
  // which an unregistered scan makes only while the first scans build the map.
  void AssessAndUpdateMap(const SolveReport& scored, bool registered, const BodyScan& body,
                          double hessian_ms, Estimate* e);
  std::vector<ImuSample> ImuCovering(double t0, double t1, std::vector<std::string>* warnings);
  void UpdateMap(const BodyScan& body, Estimate* estimate);
  // The pose a scan at `time` estimated at `state` is laid into the map at (SetMapPoses).
  Eigen::Isometry3d MapPose(double time, const NavState& state);
  // Whether the scan's points may replace farther-measured ones in full voxels
  // (trade_max_condition).
  bool MayTradeViews(const Estimate& e) const;
  // The accelerometer noise shape of the next interval from `start` (ImuTrustParams).
  AccNoiseShape ImuTrustShape(const NavState& start) const;
  // imu_trust.bias_hold_sigma: the weak directions in the body frame at `start`, along which
  // the next state's accelerometer bias is held; empty when off or none is weak.
  std::vector<Eigen::Vector3d> BiasHoldDirections(const NavState& start) const;
  // The weak directions ImuTrustShape uses, from a registered scan's LiDAR Hessian.
  void UpdateImuTrust(const SolveReport& report);
  // The LiDAR terms of `body` against the map at the IMU's `predicted` pose, for the
  // degeneracy assessment of a start scan the IMU alone carries (no solve).
  SolveReport TermsAtPrediction(const BodyScan& body, const NavState& predicted) const;
  // Direction-aware insertion: drops from points_world (the body's points, in order) those
  // whose surface is not perpendicular to every weak direction; returns how many.
  int WithholdDependentPoints(const BodyScan& body, const Eigen::Matrix3d& R_world_imu,
                              const std::vector<Eigen::Vector3d>& weak,
                              std::vector<Eigen::Vector3d>* points_world) const;
  // Gaps, saturation and sparse scans, as warnings with the scan's time.
  void ReportDataProblems(const LidarScan& scan, double previous_time,
                          std::vector<std::string>* warnings);
  // Before a scan: restarts the window past an IMU gap too long to bridge.
  void RestartAfterImuGap(const LidarScan& scan);
  // The state after an IMU gap: constant velocity from the last trusted state, for at most
  // 10 s of the gap.
  NavState AcrossGap(const NavState& before, double t_after) const;
  // After a rejected solve: the state to restart from, from the prediction if it is sane.
  NavState FallbackState(const NavState& predicted, const NavState& previous) const;
  // Restarts when the guard rejects the solve or the LiDAR has been lost for too long.
  void GuardScan(const NavState& predicted, const NavState& previous, SolveReport* report,
                 Estimate* e);
  // Counts the scans without LiDAR matches in a built map (remembering the last state the
  // LiDAR constrained); true once there are guard.max_lidar_lost_scans in a row.
  bool LidarLost(bool lidar_used, const NavState& state);
  // Clears the map and restarts the window at `state`; the next scans rebuild the map.
  void Restart(const NavState& state, DivergenceReason reason, const std::string& detail);
  void Emit(Estimate estimate);
  void Warn(std::string message);
  bool Saturated(const ImuSample& sample) const;
  // A scan that could not be matched to the IMU's clock; throws OdometryError after
  // guard.max_clock_mismatch_scans in a row.
  void CountClockMismatch(double scan_time, double imu_time);

  OdometryParams params_;
  std::unique_ptr<ThreadPool> pool_;  // before the stages that hold it
  ImuInitializer initializer_;
  ScanPreparation preparation_;
  SlidingWindowEstimator estimator_;
  DivergenceGuard guard_;
  Eigen::Vector3d init_bias_gyro_ = Eigen::Vector3d::Zero();
  DivergenceReason pending_reset_ = DivergenceReason::kNone;  // for the next estimate
  std::optional<NavState> last_lidar_state_;  // the newest state the LiDAR constrained
  int lidar_lost_scans_ = 0;                  // consecutive IMU-only scans in a built map
  int saturated_imu_ = 0;                     // samples at the IMU's range since the last scan
  int clock_mismatch_scans_ = 0;              // consecutive scans whose stamps the IMU cannot match
  degeneracy::MapUpdatePolicy policy_;
  mapping::VoxelMap map_;
  std::deque<ImuSample> imu_;
  std::deque<LidarScan> scans_;
  std::optional<double> last_scan_end_;
  int consecutive_gated_ = 0;
  int start_scans_ = 0;      // scans since initialisation, up to the bootstrap count
  int bootstrap_scans_ = 0;  // scans inserted so far, up to the bootstrap count
  std::vector<Eigen::Vector3d> imu_weak_directions_;  // world frame, ImuTrustParams
  ConstantVelocityModel motion_model_;                // lidar_only: the registered poses so far
  std::unique_ptr<CoarseAlignment> coarse_;           // lidar_only with a coarse_scale above 1
  double last_fitness_ = 0.0;                         // lidar_only: the last scan's matched share
  std::vector<std::string> pending_warnings_;
  std::vector<Estimate> queue_;
  Callback callback_;
  PoseSource map_poses_;
  std::optional<Eigen::Isometry3d> T_world_source_;  // the map poses' world in the estimator's
};

}  // namespace ealio::lio
