// The sliding-window MAP estimator of one scan (the paper's eq. (1)): a Ceres problem over
// the carried states and the new one, with IMU preintegration factors between consecutive
// states, the marginalization prior on the oldest, a linearised summary of each carried
// state's own LiDAR residuals, and GICP, point-to-plane and angle factors on the newest.
//
// After the solve the newest state's LiDAR residuals are summarised into a linear factor (so
// their information stays when the next scan rebuilds the problem), and when more than
// `window_size` states are held the oldest is marginalised by a Schur complement.
#pragma once

#include <deque>
#include <limits>
#include <memory>
#include <vector>

#include <ceres/problem.h>

#include "core/parallel.h"
#include "core/pose.h"
#include "core/preintegration.h"
#include "factors/bias_hold_factor.h"
#include "factors/imu_factor.h"
#include "factors/lidar_hessian.h"
#include "factors/marginalization_factor.h"
#include "factors/pose_manifold.h"
#include "factors/pose_prior_factor.h"
#include "factors/zero_velocity_factor.h"
#include "lio/odometry_params.h"
#include "mapping/correspondence.h"

namespace ealio::lio {

// A preprocessed scan in the IMU (body) frame at its end time.
struct BodyScan {
  double time = 0.0;
  std::vector<Eigen::Vector3d> points;       // downsampled centroids
  std::vector<Eigen::Matrix3d> covariances;  // VSCE, regularised; valid where has_covariance
  std::vector<std::uint8_t> has_covariance;
  std::vector<Eigen::Vector3d> normals;  // scan normals; valid where stable_normal
  std::vector<std::uint8_t> stable_normal;
  Eigen::Vector3d sensor_origin = Eigen::Vector3d::Zero();  // the LiDAR's origin, body frame
};

struct SolveReport {
  int gicp = 0;  // correspondences of the last round
  int point_to_plane = 0;
  int angle = 0;
  int iterations = 0;       // Levenberg-Marquardt iterations, all rounds
  bool lidar_used = false;  // false: too few correspondences (or empty map): IMU only
  bool solver_ok = true;    // false: Ceres reported a failure
  // Translation directions masked out of the LiDAR residuals (lio/weak_directions.h) in the
  // last round, world frame, weakest first.
  std::vector<Eigen::Vector3d> weak_directions;
  factors::LidarHessian hessian;  // of the last round, at the solution
  // Along the translation direction the point-to-plane terms constrain least (the weakest of
  // the Hessian's translation block), the share of their information that the range noise
  // of their plane fits alone would give (PlaneTarget::normal_noise): near or above 1 the
  // scene does not constrain it, whatever its condition number. NaN where unknown (no
  // correspondence.range_sigma, no LiDAR terms).
  double noise_share = std::numeric_limits<double>::quiet_NaN();
  double associate_ms = 0.0;
  double solve_ms = 0.0;
  double hessian_ms = 0.0;
  double marginalize_ms = 0.0;
};

class SlidingWindowEstimator {
 public:
  // `pool` (may be null: the caller's thread alone) shares the association of each scan's
  // points among its threads and must outlive the estimator; the results do not depend on it.
  explicit SlidingWindowEstimator(const OdometryParams& params, ThreadPool* pool = nullptr);
  ~SlidingWindowEstimator();

  // Starts the window at `state` with the initial prior of EstimatorParams.
  void Initialize(const NavState& state);
  // The same after a divergence or an unbridgeable IMU gap: the velocity is an estimate, not
  // a still start, so its prior is `velocity_sigma` (m/s).
  void Restart(const NavState& state, double velocity_sigma);
  bool initialized() const { return !window_.empty(); }

  // The newest state of the window.
  NavState Latest() const;
  // The world gravity the IMU factors use: GravityVector(imu.gravity), or its estimated tilt.
  Eigen::Vector3d Gravity() const;
  int window_states() const { return static_cast<int>(window_.size()); }

  // Adds the state at scan.time, predicted from Latest() by `preintegration` (which must
  // start at Latest().time), solves against `map` (the LiDAR terms are skipped while the map
  // is empty), then summarises and marginalises.
  // `still`: the IMU showed the platform at rest over the interval (lio/zero_velocity.h); the
  // new state's velocity then gets a zero-velocity factor of `zero_velocity_sigma` (m/s).
  // `hold_bias_along` (body frame, may be empty): the new state's accelerometer bias is held
  // along these directions at the predicted state's, by imu_trust.bias_hold_sigma, which must
  // then be positive (factors/bias_hold_factor.h throws std::invalid_argument otherwise).
  SolveReport AddScan(const Preintegration& preintegration, const NavState& predicted,
                      const BodyScan& scan, const mapping::VoxelMap& map, bool still = false,
                      bool use_lidar = true,
                      const std::vector<Eigen::Vector3d>& hold_bias_along = {});
  // AddScan without its last step: the window keeps its oldest state until Marginalize(), so
  // that the caller may marginalise while another thread lays the scan into the map (the two
  // share nothing). Latest() is the solved state either way.
  SolveReport SolveScan(const Preintegration& preintegration, const NavState& predicted,
                        const BodyScan& scan, const mapping::VoxelMap& map, bool still = false,
                        bool use_lidar = true,
                        const std::vector<Eigen::Vector3d>& hold_bias_along = {});
  // Summarises the newest state's LiDAR terms into it, then marginalises the states beyond
  // estimator.window_size (none after a Restart); returns the milliseconds it took.
  double Marginalize();

  // The LiDAR terms of `scan` against `map` with the body at `T_world_body`: one association
  // and no solve, so the degeneracy stage can read scans whose poses are given (a recording's
  // reference poses, no IMU). The report's correspondence counts, lidar_used and hessian are
  // set; lidar_used is false below estimator.min_correspondences position matches.
  // Needs no initialised window.
  SolveReport LidarTermsAt(const BodyScan& scan, const mapping::VoxelMap& map,
                           const Eigen::Isometry3d& T_world_body) const;

  // The LiDAR alone: `scan` registered against `map` from *T_world_body (no IMU, no window),
  // in association and solve rounds as AddScan runs them, until a solve moves no point as far
  // as the re-association distance or after `max_rounds`. *T_world_body becomes the result.
  // The report is AddScan's for the last round (counts, iterations, Hessian at the result);
  // lidar_used is false, and the pose unchanged, below estimator.min_correspondences.
  // `prior` (may be null; borrowed) joins every round's solve: the LiDAR-only motion prior. The
  // reported Hessian is the LiDAR's alone either way.
  SolveReport RegisterAt(const BodyScan& scan, const mapping::VoxelMap& map, int max_rounds,
                         Eigen::Isometry3d* T_world_body,
                         factors::PosePriorFactor* prior = nullptr) const;

 private:
  struct State {
    double time = 0.0;
    double pose[kPoseSize] = {0, 0, 0, 0, 0, 0, 1};
    double speed_bias[kSpeedBiasSize] = {0};
    std::unique_ptr<factors::ImuFactor> imu_from_previous;          // null for the oldest
    std::unique_ptr<factors::MarginalizationFactor> lidar_summary;  // null when no LiDAR
    std::unique_ptr<factors::ZeroVelocityFactor> zero_velocity;     // null unless still
    std::unique_ptr<factors::BiasHoldFactor> bias_hold;             // null unless held
  };
  struct LidarTerms;
  struct TermLists;
  struct PointMatch;

  // `matches` carries each point's map targets between the rounds of one scan: a point that
  // moved less than estimator.reassociation_distance keeps them instead of a new search.
  std::unique_ptr<LidarTerms> Associate(const BodyScan& scan, const mapping::VoxelMap& map,
                                        const State& state, std::vector<PointMatch>* matches) const;
  // Associate's work for the scan points [begin, end), with the body at (R, t).
  void AssociateRange(const BodyScan& scan, const mapping::CorrespondenceSearch& search,
                      const Eigen::Matrix3d& R, const Eigen::Vector3d& t, std::size_t begin,
                      std::size_t end, std::vector<PointMatch>* matches, TermLists* terms) const;
  // One solve; true when it moved no point within `scan_radius` of the body as far as the
  // re-association distance (converged). On the last round or once converged, it also reads
  // the LiDAR Hessian off the solved problem.
  bool Solve(State* newest, LidarTerms* terms, bool last_round, double scan_radius,
             SolveReport* report);
  // The counts and the degeneracy Hessian of `terms` at `pose` alone, into the report
  // (lidar_used set): what LidarTermsAt and RegisterAt report.
  void ReportTermsAt(LidarTerms* terms, double* pose, SolveReport* report) const;
  // The options the degeneracy stage reads the solved Hessian with, for this mode.
  factors::LidarHessianOptions DegeneracyHessianOptions() const;
  // Masks the translation directions the terms hardly constrain at the current pose (when
  // estimator.weak_directions is enabled) and records them in the report.
  void MaskWeakDirections(ceres::Problem* problem, State* newest, LidarTerms* terms,
                          SolveReport* report) const;
  // The parameter blocks of the IMU factor from a to b (the gravity tilt last, when estimated).
  std::vector<double*> ImuBlocks(State* a, State* b);
  void SummarizeLidar(State* newest, const LidarTerms& terms);
  void MarginalizeOldest();

  OdometryParams params_;
  ThreadPool* pool_;
  factors::PoseManifold pose_manifold_;
  std::deque<State> window_;
  // The newest state's LiDAR terms, from SolveScan until Marginalize() summarises them.
  std::unique_ptr<LidarTerms> unsummarized_;
  std::unique_ptr<factors::MarginalizationFactor> prior_;
  // The world gravity's tilt (estimator.estimate_gravity); kept across restarts.
  double gravity_tilt_[factors::kGravityTiltSize] = {0.0, 0.0};
  // The translation directions masked at the last scan (hysteresis, lio/weak_directions.h).
  std::vector<Eigen::Vector3d> masked_directions_;
};

NavState ToNavState(double time, const double* pose, const double* speed_bias);

}  // namespace ealio::lio
