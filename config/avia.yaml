# ealio configuration: a Livox Avia with its built-in IMU (livox_ros_driver CustomMsg on
# /livox/lidar, /livox/imu in g), extrinsic from the Avia's datasheet. No ground truth.
# The topics, input.imu_acc_unit and extrinsics.imu_lidar are required; every other key
# is optional (a missing key keeps the default shown). An unknown key is an error.
name: avia                       # a label for reports (summary.json)
threads: 0                       # threads per scan; 0 = every core (same trajectory for any count)

input:
  lidar_topic: /livox/lidar      # the LiDAR topic
  lidar_format: livox            # livox (livox_ros_driver/CustomMsg) | pointcloud2
  point_time: auto               # PointCloud2 only: auto | velodyne | ouster | hesai | livox | custom | none
                                 # (README, "Per-point time in PointCloud2")
  point_time_field: ""           # custom only: the per-point time field's name
  point_time_scale: 1.0          # custom only: the field's value times this is seconds
  point_time_absolute: false     # custom only: true: absolute time; false: after header.stamp
  imu_topic: /livox/imu          # the IMU the extrinsic below refers to; none: the LiDAR alone
  imu_acc_unit: g                # g (BMI088 in the Avia) | m/s2 (or m/s^2)
  gt_topic: ""                   # geometry_msgs/PoseStamped ground truth, for evaluation only
  start: 0.0                     # s after the bag's first message
  duration: 0.0                  # s to process; 0 = to the end
  lidar_time_offset: 0.0         # s added to the LiDAR's times to put them on the IMU's clock
                                 # (FAST-LIO's time_offset_lidar_to_imu)

extrinsics:
  imu_lidar:                     # T_imu_lidar: the LiDAR's pose in the IMU frame
    translation: [0.04165, 0.02326, -0.0284] # m, the LiDAR's origin in the IMU frame
    rotation: [0.0, 0.0, 0.0, 1.0]   # quaternion x y z w, or a row-major 3x3 matrix (9 numbers)
  imu_gt:                        # T_imu_gt: the ground-truth frame in the IMU frame
    translation: [0.0, 0.0, 0.0] # m
    rotation: [0.0, 0.0, 0.0, 1.0] # quaternion x y z w, or a row-major 3x3 matrix

# The estimator's accelerometer noise is 25x the datasheet: it must also cover what the
# model leaves out (the unknown initial bias, linearisation, undistortion); with the
# datasheet value the IMU outweighs the LiDAR and the map drags along with a velocity
# error (measured on the demo recordings, docs/results.md).
imu:                             # continuous-time noise densities (BMI088)
  acc_noise: 0.05                # m/s^2/sqrt(Hz): 25x datasheet (2.0e-3), see above
  gyro_noise: 3.0e-4             # rad/s/sqrt(Hz)
  acc_bias_walk: 5.0e-5          # m/s^3/sqrt(Hz)
  gyro_bias_walk: 5.0e-6         # rad/s^2/sqrt(Hz)
  gravity: 9.80665               # m/s^2
  max_gap: 0.05                  # s; a larger gap between IMU samples is reported
  acc_range: 78.45               # m/s^2; a sample at the range is saturated (0: unknown)
  gyro_range: 34.91              # rad/s; BMI088 as the Avia sets it: 8 g, 2000 deg/s

init:                            # static initialisation
  duration: 1.0                  # s of still data at least, averaged for gravity and gyro bias
  max_acc_std: 0.2               # m/s^2; more means the platform moves
  max_gyro_std: 0.05             # rad/s
  gravity_tolerance: 0.5         # m/s^2; a larger mismatch is a unit error
  max_duration: 1.0              # s; the average may go on while the platform stays still (at
                                 # most duration: a fixed window; see docs/results.md)
  onset_sigma: 6.0               # motion onset: a 0.2 s chunk whose mean leaves the still
                                 # average by this many standard errors, or whose noise grows
                                 # this many times

preprocess:
  point_stride: 1                # every k-th raw point is used (FAST-LIO's point_filter_num)
  max_line_jitter: 0.0           # m; a point whose range jumps by more than this along its laser
                                 # line (its second difference) is dropped:
                                 # foliage, edges (ring LiDARs, docs/results.md); 0: off
  min_range: 1.0                 # m; the blind zone
  max_range: 150.0               # m
  voxel_size: 0.5                # m; downsampling grid
  min_neighbors: 6               # VSCE: centroids in the 3x3x3 block for a covariance

normals:                         # multi-radius normals for the angle residual
  radii: [0.5, 1.0]              # m
  min_neighbors: 6               # points a radius needs for a normal
  max_angle_deg: 10.0            # the radii's normals must agree within this
  min_planarity: 0.9             # 1 - l_min / l_mid of every radius's points, 0..1: flat enough

map:
  voxel_size: 0.5                # m
  capacity: 200000               # voxels held at most (LRU eviction beyond)
  num_buckets: 4194304           # hash buckets; a collision replaces the old voxel
  max_points_per_voxel: 20       # points a voxel keeps; then only replace_range_ratio changes it
  min_points_for_covariance: 6   # points before a voxel has a plane and a covariance
  min_point_spacing: 0.05        # m; a point this close to one its voxel holds is not added, so
                                 # a voxel holds several scans' lines, not the first scan's one
                                 # (one line fits any plane through it; docs/results.md)
  replace_range_ratio: 0.0       # mode full: a full voxel trades its farthest-measured point for
                                 # one measured from at most 1/this of that range, by a scan
                                 # map_update.trade_max_condition allows (0: off; docs/results.md)

correspondence:
  gicp_rule: first_valid         # first_valid | nearest_mean
  plane_k: 5                     # neighbours a plane is fitted to
  plane_radius: 0.5              # m
  plane_max_residual: 0.1        # m
  plane_max_voxel_angle_deg: 0.0 # the fit must agree this close with its voxel's plane (0: off)
  range_sigma: 0.02              # m, the LiDAR's range noise (Avia: 2 cm, 1 sigma): plane fits
                                 # take it out of their neighbours' scatter, along each
                                 # one's beam (0: off; docs/results.md)

estimator:
  mode: full                     # baseline | angle | full (the paper's ablation)
  window_size: 1                 # states carried between scans
  outer_iterations: 3            # association + solve rounds per scan at most
  reassociation_distance: 0.02   # m; a point that moved less keeps its targets next round
  solver_iterations: 4           # Levenberg-Marquardt iterations per round
  use_gicp: true                 # GICP residuals to the voxels' means
  use_point_to_plane: true       # point-to-plane residuals to k-NN plane fits
  gicp_epsilon: 1.0e-6           # m^2
  gicp_weight: 1.0               # scale of the GICP residuals (their covariances set the rest)
  gicp_along_normal_planarity: 0.0 # a GICP target voxel at least this planar constrains along
                                 # its normal only (a voxel mean is no correspondence along its
                                 # plane); above 1: full GICP information everywhere
  point_to_plane_weight: 20.0    # 1/sigma
  angle_type: paper              # paper (1 - u.d2, eq. 3) | cross (u x d2)
  angle_weight: 20.0             # 1/sigma of the angle residual (unitless, 1 - cos)
  gicp_loss: {type: none, scale: 1.0}            # none | huber | cauchy
  point_to_plane_loss: {type: none, scale: 1.0} # none | huber | cauchy; scale in m
  angle_loss: {type: none, scale: 1.0} # none | huber | cauchy; scale in the residual's units
  max_point_to_plane_distance: 0.5 # m
  max_gicp_distance: 1.0         # m
  max_normal_angle_deg: 30.0     # scan vs map normal for an angle residual
  min_correspondences: 50        # point-to-plane + GICP matches (not angle) a scan needs
  register_start_scans: false    # false: the IMU alone carries the 5 scans that build the first
                                 # map (registered against one to four scans, they took up its
                                 # tilt; docs/results.md); true: they are registered too
  assess_start_scans: true       # the map gate judges them at the IMU's pose
  init_position_sigma: 1.0e-3    # m, the first state's prior
  init_attitude_sigma: 1.0e-2    # rad, roll and pitch (from the still start's gravity)
  init_yaw_sigma: 1.0e-3         # rad; the yaw is a gauge freedom, fixed at 0
  init_velocity_sigma: 0.05      # m/s (the still start: at rest)
  init_acc_bias_sigma: 0.1       # m/s^2
  init_gyro_bias_sigma: 5.0e-3   # rad/s (around the still start's mean rate)
  estimate_gravity: true         # estimate the world gravity's tilt (a still start puts a
                                 # horizontal accelerometer bias into the vertical)
  gravity_tilt_sigma: 0.02       # rad, its prior at the still start's vertical

weak_directions:                 # translation the scan's LiDAR residuals hardly constrain
  enabled: false                 # mask it out of them: along it the state comes from the IMU alone
  max_condition: 100.0           # weak: an eigenvalue of H_tt below lambda_max / this
  release_condition: 10.0        # a masked direction stays masked until its information
                                 # exceeds lambda_max / this
  max_noise_share: 0.0           # also masked, whatever `enabled` says: the weakest direction
                                 # when its plane fits' range noise alone would give this
                                 # share of its information or more (a blank wall, which
                                 # kappa does not see); 0: off

zero_velocity:                   # zero-velocity updates while the IMU shows the platform still
  enabled: false                 # reported per scan in scans.csv (still)
  max_acc_std: 0.05              # m/s^2 over the scan, every axis
  max_gyro_std: 0.01             # rad/s over the scan, every axis
  max_gyro_rate: 0.01            # rad/s, |mean angular rate - gyroscope bias|
  max_gravity_deviation: 0.1     # m/s^2, mean specific force less rest's at the state's
                                 # attitude and bias, along gravity (a still start
                                 # leaves the bias along it unresolved) ...
  max_horizontal_deviation: 0.05 # m/s^2, ... and across it (a change of speed shows there)
  max_speed: 0.2                 # m/s, the state's speed, predicted by the IMU (the IMU alone
                                 # cannot tell rest from a smooth drive at constant speed)
  min_samples: 8                 # IMU samples a scan needs to be called still
  velocity_sigma: 0.005          # m/s, the zero-velocity factor's standard deviation

degeneracy:                      # the paper's eqs. (10)-(15)
  alpha: 0.5                     # rotation vs translation in s_struct
  gamma: 0.7                     # s_struct vs s_angle in s_deg
  epsilon: 1.0e-6                # eq. (10): floor of lambda_min, in the units of H
  score_mapping: log             # log (default) | observability (eq. 11 turned over) | literal
  log_decades: 2.0               # log mapping: decades of kappa per factor of 1/e
  hessian_point_to_plane: true   # residuals whose J^T J forms H
  hessian_angle: true            # the angle residuals (paper: yes)
  hessian_gicp: false            # the GICP residuals (paper: no)
  hessian_apply_loss: true       # J reweighted by the robust loss, as the solver saw it

map_update:                      # the degeneracy-guided voxel update (mode full)
  tau_global: 0.56               # s_deg below this: the scan does not enter the map (both
                                 # blocks at kappa 100, see degeneracy/map_update_policy.h)
  beta: 0.8                      # q_v <- beta q_v + (1 - beta) s_deg
  protect_confidence: 0.80       # a voxel with q_v at least this is protected ...
  protect_margin: 0.10           # ... from scans whose s_deg is more than this below q_v
  max_consecutive_gated: 10      # then one scan is inserted anyway (0: never)
  trade_max_condition: 30.0      # a scan with kappa_r and kappa_t below this may let full voxels
                                 # trade far views for its near ones (map.replace_range_ratio)
  policy: unmapped               # paper (s_deg < tau_global gates the scan) | uncertainty
                                 # (gates where the pose's standard deviation, translation or
                                 # rotation times the lever, exceeds uncertainty_fraction of
                                 # map.voxel_size) |
                                 # direction_aware (every scan enters; while it is weak along a
                                 # translation direction only points on surfaces parallel to it) |
                                 # unmapped (a scan the paper's gate refuses still creates
                                 # voxels where the map has none, and touches no existing one)
  uncertainty_fraction: 0.1      # uncertainty: of map.voxel_size
  uncertainty_lever: 10.0        # m; uncertainty: a rotation error's reach
  direction_max_condition: 100.0 # direction_aware: kappa_t above this makes its direction weak
  direction_max_normal_cos: 0.259 # direction_aware: |normal . d| at most this (75 deg) enters

guard:                           # divergence guard: a state out of these bounds is not kept;
                                 # the map is cleared and odometry restarts from the last
                                 # trusted state (reported in scans.csv and summary.json)
  enabled: true                  # false: every solve is kept
  max_speed: 30.0                # m/s
  max_acc_bias: 1.0              # m/s^2
  max_gyro_bias: 0.2             # rad/s
  max_jump: 1.0                  # m the solve may move the pose off its IMU prediction
  max_jump_deg: 10.0             # deg, the same for the attitude
  max_solver_failures: 3         # consecutive
  reset_imu_gap: 1.0             # s; a longer IMU gap restarts instead of being bridged
  reset_velocity_sigma: 1.0      # m/s, the restarted state's velocity prior
  max_lidar_lost_scans: 10       # consecutive scans without LiDAR matches in a built map
  max_lidar_gap: 0.5             # s between scans; a longer one is reported
  max_clock_offset: 1.0          # s; LiDAR and IMU stamps further apart are a clock mismatch
  max_clock_mismatch_scans: 100  # consecutive scans without IMU at their time, then stop
lidar_only:                      # input.imu_topic: none (or ealio_run --clouds without --imu_csv)
  acceleration_sigma: 2.0        # m/s^2 the constant-velocity model leaves out; prior = it * dt^2
  angular_acceleration_sigma: 2.0  # rad/s^2, the same for the rotation
  max_rounds: 10                 # association + solve rounds per scan at most
  coarse_scale: 4.0              # first registered against a map this many times coarser; 1 = off
imu_trust:                       # the IMU along the LiDAR's weak directions
  weak_acc_noise_scale: 1.0      # times imu.acc_noise along them; 1 = off (measured, not kept)
  bias_hold_sigma: 0.0           # m/s^2 a scan: the acc. bias held along them; 0 = off (not kept)
  max_condition: 30.0            # a direction of H_tt below lambda_max / this is weak
  release_condition: 10.0        # it stays weak until above lambda_max / this
