// Every parameter of the odometry pipeline, as plain structs with their defaults. YAML is read
// into them in one place, lio/config.cc.
#pragma once

#include <string>

#include <Eigen/Geometry>

#include "core/preintegration.h"
#include "degeneracy/degeneracy_score.h"
#include "degeneracy/map_update_policy.h"
#include "factors/angle_factor.h"
#include "factors/gicp_factor.h"
#include "factors/lidar_hessian.h"
#include "factors/loss.h"
#include "lio/constant_velocity.h"
#include "lio/divergence_guard.h"
#include "lio/imu_initializer.h"
#include "lio/weak_directions.h"
#include "lio/zero_velocity.h"
#include "mapping/correspondence.h"
#include "mapping/normals.h"
#include "mapping/preprocess.h"
#include "mapping/voxel_map.h"

namespace ealio::lio {

// The paper's ablation (Sec. IV-C), one switch:
//   kBaseline  GICP + point-to-plane, plain map update (the iG-LIO-like reference)
//   kAngle     + the normal-vector angle residual ("Ours (w/o Deg)")
//   kFull      + the degeneracy-aware map update ("Ours (Full)")
enum class Mode { kBaseline, kAngle, kFull };

const char* ToString(Mode mode);

struct EstimatorParams {
  Mode mode = Mode::kFull;
  // States carried from one scan to the next; the solve covers these plus the new one. 1 is
  // the pure MAP update of the paper's eq. (1) with the IMU prior.
  int window_size = 1;
  int outer_iterations = 3;  // association + solve rounds per scan at most
  // A point whose world position moved less than this since its last search keeps its
  // targets in the next round (0: search every round). The voxel and the neighbours found
  // again would be the same but for points near a voxel face.
  double reassociation_distance = 0.02;  // m
  int solver_iterations = 4;             // Levenberg-Marquardt iterations per round
  bool use_gicp = true;
  bool use_point_to_plane = true;
  factors::GicpParams gicp;
  // A GICP target whose voxel is at least this planar (mapping::SurfaceShape::planarity)
  // constrains the point only along the voxel's normal (GicpTerm::CreateAlongNormal): a
  // voxel mean is no correspondence along its plane. Above 1: every target keeps the full
  // information. 0 (every target; the map regularises every voxel's covariance into a plane
  // anyway) measured best on the suite (docs/results.md).
  double gicp_along_normal_planarity = 0.0;
  double point_to_plane_weight = 20.0;  // 1/sigma: 5 cm of plane noise
  factors::AngleParams angle{factors::AngleResidualType::kPaperDot, 20.0, 1e-6};
  // Robust losses; with kNone the points of a type share one batched residual block.
  factors::LossParams gicp_loss;
  factors::LossParams point_to_plane_loss;
  factors::LossParams angle_loss;
  // Correspondences farther than these are outliers and not used.
  double max_point_to_plane_distance = 0.5;  // m
  double max_gicp_distance = 1.0;            // m, to the voxel mean
  double max_normal_angle_deg = 30.0;        // scan normal vs map normal, for the angle term
  // Below this many point-to-plane and GICP correspondences (angle residuals constrain no
  // position and do not count) the scan is not used (IMU only) and is reported.
  int min_correspondences = 50;
  // Whether the scans that build the first map (the bootstrap) are registered against it.
  // Matched to a map of one to four downsampled scans (few planes, no covariances) they pick up
  // its tilt, 0.1-0.3 deg, and keep it for the whole run; the IMU alone carries them over the
  // bootstrap's 0.5 s within millimetres. A restart's bootstrap is registered either way: its
  // velocity is not known from a still start.
  bool register_start_scans = false;
  // Start scans the IMU alone carries are assessed at their predicted pose, so that the map
  // gate (mode full) judges them as it judges registered ones.
  bool assess_start_scans = true;
  // Initial prior (standard deviations) on the first state.
  double init_position_sigma = 1e-3;   // m
  double init_attitude_sigma = 1e-2;   // rad, roll and pitch from gravity
  double init_yaw_sigma = 1e-3;        // rad: the yaw is a gauge freedom, fixed at 0
  double init_velocity_sigma = 0.05;   // m/s, the platform starts still
  double init_acc_bias_sigma = 0.1;    // m/s^2
  double init_gyro_bias_sigma = 5e-3;  // rad/s
  // The world gravity's tilt (core/preintegration.h TiltedGravity) is estimated with the states,
  // from a prior of gravity_tilt_sigma at zero: the still start puts a horizontal accelerometer
  // bias into the world's vertical, and only a turn separates the two again. Off: gravity is
  // (0, 0, -g) in the world the still start fixed. On: measured better on the suite
  // (docs/results.md).
  bool estimate_gravity = true;
  double gravity_tilt_sigma = 0.02;  // rad (twice init_acc_bias_sigma / g)
  // Translation directions the scan's LiDAR residuals hardly constrain are masked out of them.
  WeakDirectionParams weak_directions;
};

// Direction-aware IMU trust. Along a translation direction the LiDAR hardly measures (a
// tunnel's axis), its residuals still pull a little, and summed over thousands of points that
// outweighs an IMU factor built from a conservative accelerometer noise: the position is pinned
// to the map and the bias absorbs the motion. Along the directions the last registered scan's
// LiDAR Hessian marks weak (lio/weak_directions.h, H_tt's condition), the preintegration takes
// the accelerometer noise density as weak_acc_noise_scale * imu.acc_noise (core/preintegration.h
// AccNoiseShape); across them, and everywhere the geometry is good, it is unchanged. 1: off.
struct ImuTrustParams {
  double weak_acc_noise_scale = 1.0;
  // m/s^2 per scan: along the weak directions the accelerometer bias is held at its last
  // estimate with this standard deviation (factors/bias_hold_factor.h); 0: not held.
  double bias_hold_sigma = 0.0;
  WeakDirectionParams directions{true, 30.0, 10.0};
};

struct OdometryParams {
  ImuNoiseParams imu;
  ImuTrustParams imu_trust;
  ImuInitParams init;
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  double max_imu_gap = 0.05;  // s: a larger gap between IMU samples is reported
  // The IMU's measurement ranges; a sample at its range is reported as saturated. 0: unknown.
  double imu_acc_range = 0.0;   // m/s^2
  double imu_gyro_range = 0.0;  // rad/s
  mapping::PreprocessParams preprocess;
  mapping::NormalParams normals;
  mapping::VoxelMapParams map;
  mapping::CorrespondenceParams correspondence;
  EstimatorParams estimator;
  ZeroVelocityParams zero_velocity;
  degeneracy::DegeneracyParams degeneracy;
  degeneracy::MapUpdateParams map_update;
  factors::LidarHessianOptions hessian;
  // In kFull, after this many consecutive gated scans the next one is inserted anyway, so a
  // long degenerate stretch cannot starve the map while the platform moves on (ealio's choice;
  // the paper does not say). 0 disables the override.
  int max_consecutive_gated = 10;
  // In kFull, a scan whose rotation and translation blocks are both conditioned below this
  // lets full voxels trade far-measured points for its nearer ones (map.replace_range_ratio);
  // a scan without an assessment (the other modes) never trades. Along a direction the scene
  // does not constrain, a near view is no better than a far one (docs/results.md).
  double trade_max_condition = 30.0;
  GuardParams guard;
  // Threads that share each scan's undistortion, preprocessing, normals and association
  // (0: every core this process may run on). The trajectory is the same for any count: the
  // work is cut into chunks that do not depend on it (core/parallel.h).
  int threads = 0;
  // Without an IMU (input.imu_topic: none): a constant-velocity motion prior in its place.
  LidarOnlyParams lidar_only;
  // Copies each scan's downsampled, undistorted points into its Estimate (points_imu), for a
  // caller that shows the registered scan (the live node); off, nothing is copied.
  bool keep_scan_points = false;
};

// Applies the mode to the dependent switches (angle residual, map-update policy, Hessian).
void ApplyMode(Mode mode, OdometryParams* params);

// The voxel map's parameters: `map`, keeping the points' beam directions when the plane fits
// correct for the range noise (correspondence.range_sigma), which needs them.
mapping::VoxelMapParams MapParams(const OdometryParams& params);

}  // namespace ealio::lio
