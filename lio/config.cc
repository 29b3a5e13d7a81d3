#include "lio/config.h"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "io/point_cloud.h"

namespace ealio::lio {
namespace {

// A rotation given as [qx, qy, qz, qw] or as a row-major 3x3 matrix (FAST-LIO's and iG-LIO's
// `extrinsic_R`), checked to be a rotation to the file's printed precision.
Eigen::Matrix3d RotationFrom(const std::vector<double>& v, const std::string& what) {
  if (v.size() == 4) {
    const Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
    if (std::abs(q.norm() - 1.0) > 1e-3) throw ConfigError(what + " is not a unit quaternion");
    return q.normalized().toRotationMatrix();
  }
  if (v.size() == 9) {
    const Eigen::Matrix3d R =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.data());
    if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0) {
      throw ConfigError(what + " is not a rotation matrix (orthonormal, determinant +1)");
    }
    // The nearest rotation, so that a matrix printed to 4-6 digits composes exactly.
    return Eigen::Quaterniond(R).normalized().toRotationMatrix();
  }
  throw ConfigError(what + " must be [qx, qy, qz, qw] or a row-major 3x3 matrix (9 numbers)");
}

// A transform as `translation: [x, y, z]` and `rotation` (see RotationFrom) under `key`.
void ReadTransform(YamlReader& r, const std::string& key, Eigen::Isometry3d* T) {
  Eigen::Vector3d t = T->translation();
  std::vector<double> q;
  r.Read(key + ".translation", &t);
  if (r.Read(key + ".rotation", &q)) {
    T->linear() = RotationFrom(q, r.name() + ": key '" + key + ".rotation'");
  }
  T->translation() = t;
}

void ReadLoss(YamlReader& r, const std::string& key, factors::LossParams* loss) {
  std::string type;
  if (r.ReadChoice(key + ".type", {"none", "huber", "cauchy"}, &type)) {
    loss->type = factors::LossTypeFromString(type);
  }
  r.Read(key + ".scale", &loss->scale);
}

void ReadInput(YamlReader& r, io::BagReaderParams* in) {
  r.Read("input.lidar_topic", &in->lidar_topic);
  std::string format;
  if (r.ReadChoice("input.lidar_format", {"livox", "pointcloud2"}, &format)) {
    in->lidar_format =
        format == "livox" ? io::LidarFormat::kLivoxCustom : io::LidarFormat::kPointCloud2;
  }
  std::vector<std::string> conventions;
  for (io::TimeConvention c : io::AllTimeConventions())
    conventions.push_back(io::TimeConventionName(c));
  std::string time;
  if (r.ReadChoice("input.point_time", conventions, &time)) {
    for (io::TimeConvention c : io::AllTimeConventions()) {
      if (time == io::TimeConventionName(c)) in->cloud.time = c;
    }
  }
  r.Read("input.point_time_field", &in->cloud.time_field);
  r.Read("input.point_time_scale", &in->cloud.time_scale);
  r.Read("input.point_time_absolute", &in->cloud.time_absolute);
  r.Read("input.imu_topic", &in->imu_topic);
  std::string unit;
  if (r.ReadChoice("input.imu_acc_unit", {"g", "m/s2", "m/s^2"}, &unit)) {
    in->imu_acc_scale = unit == "g" ? io::kStandardGravity : 1.0;
  }
  r.Read("input.gt_topic", &in->gt_topic);
  r.Read("input.start", &in->start);
  r.Read("input.duration", &in->duration);
  r.Read("input.lidar_time_offset", &in->lidar_time_offset);
}

void ReadImuTrust(YamlReader& r, ImuTrustParams* t) {
  r.Read("imu_trust.weak_acc_noise_scale", &t->weak_acc_noise_scale);
  r.Read("imu_trust.bias_hold_sigma", &t->bias_hold_sigma);
  r.Read("imu_trust.max_condition", &t->directions.max_condition);
  r.Read("imu_trust.release_condition", &t->directions.release_condition);
}

void ReadImu(YamlReader& r, OdometryParams* p) {
  r.Read("imu.acc_noise", &p->imu.acc_noise);
  r.Read("imu.gyro_noise", &p->imu.gyro_noise);
  r.Read("imu.acc_bias_walk", &p->imu.acc_bias_walk);
  r.Read("imu.gyro_bias_walk", &p->imu.gyro_bias_walk);
  r.Read("imu.gravity", &p->imu.gravity);
  r.Read("imu.max_gap", &p->max_imu_gap);
  r.Read("imu.acc_range", &p->imu_acc_range);
  r.Read("imu.gyro_range", &p->imu_gyro_range);
  p->init.gravity = p->imu.gravity;
  r.Read("init.duration", &p->init.duration);
  r.Read("init.max_duration", &p->init.max_duration);
  r.Read("init.onset_sigma", &p->init.onset_sigma);
  r.Read("init.max_acc_std", &p->init.max_acc_std);
  r.Read("init.max_gyro_std", &p->init.max_gyro_std);
  r.Read("init.gravity_tolerance", &p->init.gravity_tolerance);
}

void ReadMapping(YamlReader& r, OdometryParams* p) {
  r.Read("preprocess.point_stride", &p->preprocess.point_stride);
  r.Read("preprocess.max_line_jitter", &p->preprocess.max_line_jitter);
  r.Read("preprocess.min_range", &p->preprocess.min_range);
  r.Read("preprocess.max_range", &p->preprocess.max_range);
  r.Read("preprocess.voxel_size", &p->preprocess.voxel_size);
  r.Read("preprocess.min_neighbors", &p->preprocess.min_neighbors);
  r.Read("normals.radii", &p->normals.radii);
  r.Read("normals.min_neighbors", &p->normals.min_neighbors);
  r.Read("normals.max_angle_deg", &p->normals.max_angle_deg);
  r.Read("normals.min_planarity", &p->normals.min_planarity);
  r.Read("map.voxel_size", &p->map.voxel_size);
  r.Read("map.capacity", &p->map.capacity);
  r.Read("map.num_buckets", &p->map.num_buckets);
  r.Read("map.max_points_per_voxel", &p->map.max_points_per_voxel);
  r.Read("map.min_points_for_covariance", &p->map.min_points_for_covariance);
  r.Read("map.min_point_spacing", &p->map.min_point_spacing);
  r.Read("map.replace_range_ratio", &p->map.replace_range_ratio);
  std::string rule;
  if (r.ReadChoice("correspondence.gicp_rule", {"first_valid", "nearest_mean"}, &rule)) {
    p->correspondence.gicp_rule = rule == "first_valid" ? mapping::GicpTargetRule::kFirstValid
                                                        : mapping::GicpTargetRule::kNearestMean;
  }
  r.Read("correspondence.plane_k", &p->correspondence.plane_k);
  r.Read("correspondence.plane_radius", &p->correspondence.plane_radius);
  r.Read("correspondence.plane_max_residual", &p->correspondence.plane_max_residual);
  r.Read("correspondence.plane_max_voxel_angle_deg", &p->correspondence.plane_max_voxel_angle_deg);
  r.Read("correspondence.range_sigma", &p->correspondence.range_sigma);
}

void ReadEstimator(YamlReader& r, OdometryParams* p) {
  EstimatorParams& e = p->estimator;
  std::string mode;
  if (r.ReadChoice("estimator.mode", {"baseline", "angle", "full"}, &mode))
    e.mode = ParseMode(mode);
  r.Read("estimator.window_size", &e.window_size);
  r.Read("estimator.outer_iterations", &e.outer_iterations);
  r.Read("estimator.reassociation_distance", &e.reassociation_distance);
  r.Read("estimator.solver_iterations", &e.solver_iterations);
  r.Read("estimator.use_gicp", &e.use_gicp);
  r.Read("estimator.use_point_to_plane", &e.use_point_to_plane);
  r.Read("estimator.gicp_epsilon", &e.gicp.epsilon);
  r.Read("estimator.gicp_weight", &e.gicp.weight);
  r.Read("estimator.gicp_along_normal_planarity", &e.gicp_along_normal_planarity);
  r.Read("estimator.point_to_plane_weight", &e.point_to_plane_weight);
  std::string angle;
  if (r.ReadChoice("estimator.angle_type", {"paper", "cross"}, &angle)) {
    e.angle.type = angle == "paper" ? factors::AngleResidualType::kPaperDot
                                    : factors::AngleResidualType::kCross;
  }
  r.Read("estimator.angle_weight", &e.angle.weight);
  ReadLoss(r, "estimator.gicp_loss", &e.gicp_loss);
  ReadLoss(r, "estimator.point_to_plane_loss", &e.point_to_plane_loss);
  ReadLoss(r, "estimator.angle_loss", &e.angle_loss);
  r.Read("estimator.max_point_to_plane_distance", &e.max_point_to_plane_distance);
  r.Read("estimator.max_gicp_distance", &e.max_gicp_distance);
  r.Read("estimator.max_normal_angle_deg", &e.max_normal_angle_deg);
  r.Read("estimator.min_correspondences", &e.min_correspondences);
  r.Read("estimator.register_start_scans", &e.register_start_scans);
  r.Read("estimator.assess_start_scans", &e.assess_start_scans);
  r.Read("estimator.init_position_sigma", &e.init_position_sigma);
  r.Read("estimator.init_attitude_sigma", &e.init_attitude_sigma);
  r.Read("estimator.init_yaw_sigma", &e.init_yaw_sigma);
  r.Read("estimator.init_velocity_sigma", &e.init_velocity_sigma);
  r.Read("estimator.init_acc_bias_sigma", &e.init_acc_bias_sigma);
  r.Read("weak_directions.enabled", &e.weak_directions.enabled);
  r.Read("weak_directions.max_condition", &e.weak_directions.max_condition);
  r.Read("weak_directions.release_condition", &e.weak_directions.release_condition);
  r.Read("weak_directions.max_noise_share", &e.weak_directions.max_noise_share);
  ZeroVelocityParams& z = p->zero_velocity;
  r.Read("zero_velocity.enabled", &z.enabled);
  r.Read("zero_velocity.max_acc_std", &z.max_acc_std);
  r.Read("zero_velocity.max_gyro_std", &z.max_gyro_std);
  r.Read("zero_velocity.max_gyro_rate", &z.max_gyro_rate);
  r.Read("zero_velocity.max_gravity_deviation", &z.max_gravity_deviation);
  r.Read("zero_velocity.max_horizontal_deviation", &z.max_horizontal_deviation);
  r.Read("zero_velocity.max_speed", &z.max_speed);
  r.Read("zero_velocity.min_samples", &z.min_samples);
  r.Read("zero_velocity.velocity_sigma", &z.velocity_sigma);
  r.Read("estimator.init_gyro_bias_sigma", &e.init_gyro_bias_sigma);
  r.Read("estimator.estimate_gravity", &e.estimate_gravity);
  r.Read("estimator.gravity_tilt_sigma", &e.gravity_tilt_sigma);
}

void ReadGatePolicy(YamlReader& r, degeneracy::MapUpdateParams* m) {
  std::string policy;
  if (r.ReadChoice("map_update.policy", {"paper", "uncertainty", "direction_aware", "unmapped"},
                   &policy)) {
    m->policy = policy == "paper"             ? degeneracy::GatePolicy::kPaper
                : policy == "uncertainty"     ? degeneracy::GatePolicy::kUncertainty
                : policy == "direction_aware" ? degeneracy::GatePolicy::kDirectionAware
                                              : degeneracy::GatePolicy::kUnmapped;
  }
  r.Read("map_update.uncertainty_fraction", &m->uncertainty_fraction);
  r.Read("map_update.uncertainty_lever", &m->uncertainty_lever);
  r.Read("map_update.direction_max_condition", &m->direction_max_condition);
  r.Read("map_update.direction_max_normal_cos", &m->direction_max_normal_cos);
}

void ReadDegeneracy(YamlReader& r, OdometryParams* p) {
  r.Read("degeneracy.alpha", &p->degeneracy.alpha);
  r.Read("degeneracy.gamma", &p->degeneracy.gamma);
  r.Read("degeneracy.epsilon", &p->degeneracy.epsilon);
  std::string mapping;
  if (r.ReadChoice("degeneracy.score_mapping", {"observability", "literal", "log"}, &mapping)) {
    p->degeneracy.mapping = mapping == "observability" ? degeneracy::ScoreMapping::kObservability
                            : mapping == "literal"     ? degeneracy::ScoreMapping::kLiteral
                                                   : degeneracy::ScoreMapping::kLogObservability;
  }
  r.Read("degeneracy.log_decades", &p->degeneracy.log_decades);
  r.Read("degeneracy.hessian_point_to_plane", &p->hessian.use_point_to_plane);
  r.Read("degeneracy.hessian_angle", &p->hessian.use_angle);
  r.Read("degeneracy.hessian_gicp", &p->hessian.use_gicp);
  r.Read("degeneracy.hessian_apply_loss", &p->hessian.apply_loss);
  r.Read("map_update.tau_global", &p->map_update.tau_global);
  r.Read("map_update.beta", &p->map_update.beta);
  r.Read("map_update.protect_confidence", &p->map_update.protect_confidence);
  r.Read("map_update.protect_margin", &p->map_update.protect_margin);
  r.Read("map_update.max_consecutive_gated", &p->max_consecutive_gated);
  r.Read("map_update.trade_max_condition", &p->trade_max_condition);
  ReadGatePolicy(r, &p->map_update);
}

void ReadGuard(YamlReader& r, GuardParams* g) {
  r.Read("guard.enabled", &g->enabled);
  r.Read("guard.max_speed", &g->max_speed);
  r.Read("guard.max_acc_bias", &g->max_acc_bias);
  r.Read("guard.max_gyro_bias", &g->max_gyro_bias);
  r.Read("guard.max_jump", &g->max_jump);
  r.Read("guard.max_jump_deg", &g->max_jump_deg);
  r.Read("guard.max_solver_failures", &g->max_solver_failures);
  r.Read("guard.reset_imu_gap", &g->reset_imu_gap);
  r.Read("guard.reset_velocity_sigma", &g->reset_velocity_sigma);
  r.Read("guard.max_lidar_lost_scans", &g->max_lidar_lost_scans);
  r.Read("guard.max_lidar_gap", &g->max_lidar_gap);
  r.Read("guard.max_clock_offset", &g->max_clock_offset);
  r.Read("guard.max_clock_mismatch_scans", &g->max_clock_mismatch_scans);
}

// Keys without a safe default: an identity extrinsic or a missing topic would run without
// a word and give a wrong trajectory.
void RequireKeys(const YamlReader& r, bool lidar_only) {
  for (const std::string& key : SensorKeys()) {
    if (lidar_only && key == "input.imu_acc_unit") continue;
    if (!r.Has(key)) throw ConfigError(r.name() + ": missing required key '" + key + "'");
  }
}

// `input.imu_topic: none` runs the LiDAR alone (lio/constant_velocity.h): no IMU is read.
void ReadLidarOnly(YamlReader& r, Config* c) {
  if (c->input.imu_topic == "none") {
    c->input.imu_topic.clear();
    c->odometry.lidar_only.enabled = true;
  }
  LidarOnlyParams& l = c->odometry.lidar_only;
  r.Read("lidar_only.acceleration_sigma", &l.acceleration_sigma);
  r.Read("lidar_only.angular_acceleration_sigma", &l.angular_acceleration_sigma);
  r.Read("lidar_only.max_rounds", &l.max_rounds);
  r.Read("lidar_only.coarse_scale", &l.coarse_scale);
}

// One range rule for the keys of a file: the message names the file, the key, the value and
// what it must be.
class RangeCheck {
 public:
  explicit RangeCheck(const std::string& file) : file_(file) {}
  void Positive(const char* key, double v) const { Rule(key, v, "> 0", v > 0.0); }
  void NonNegative(const char* key, double v) const { Rule(key, v, ">= 0", v >= 0.0); }
  void AtLeast(const char* key, double v, double lo) const {
    Rule(key, v, ">= " + Number(lo), v >= lo);
  }
  void Within(const char* key, double v, double lo, double hi) const {
    Rule(key, v, "in [" + Number(lo) + ", " + Number(hi) + "]", v >= lo && v <= hi);
  }
  void Rule(const std::string& key, double v, const std::string& rule, bool ok) const {
    if (!ok) {
      throw ConfigError(file_ + ": key '" + key + "' is " + Number(v) + ", it must be " + rule);
    }
  }
  void NotEmpty(const char* key, const std::string& v) const {
    if (v.empty()) throw ConfigError(file_ + ": key '" + std::string(key) + "' must not be empty");
  }

 private:
  static std::string Number(double v) {
    std::ostringstream ss;
    ss << v;
    return ss.str();
  }
  std::string file_;
};

void CheckInputAndImuRanges(const RangeCheck& k, const Config& c) {
  k.NotEmpty("input.lidar_topic", c.input.lidar_topic);
  if (!c.odometry.lidar_only.enabled) k.NotEmpty("input.imu_topic", c.input.imu_topic);
  k.Positive("lidar_only.acceleration_sigma", c.odometry.lidar_only.acceleration_sigma);
  k.Positive("lidar_only.angular_acceleration_sigma",
             c.odometry.lidar_only.angular_acceleration_sigma);
  k.AtLeast("lidar_only.max_rounds", c.odometry.lidar_only.max_rounds, 1);
  k.Within("lidar_only.coarse_scale", c.odometry.lidar_only.coarse_scale, 1.0, 64.0);
  k.NonNegative("input.start", c.input.start);
  k.Within("input.lidar_time_offset", c.input.lidar_time_offset, -1.0, 1.0);
  k.Positive("input.point_time_scale", c.input.cloud.time_scale);
  if (c.input.cloud.time == io::TimeConvention::kCustom) {
    k.NotEmpty("input.point_time_field", c.input.cloud.time_field);
  }
  const OdometryParams& p = c.odometry;
  k.NonNegative("threads", p.threads);
  k.Positive("imu.acc_noise", p.imu.acc_noise);
  k.Positive("imu.gyro_noise", p.imu.gyro_noise);
  k.Positive("imu.acc_bias_walk", p.imu.acc_bias_walk);
  k.Positive("imu.gyro_bias_walk", p.imu.gyro_bias_walk);
  k.Within("imu.gravity", p.imu.gravity, 1.0, 100.0);
  k.Positive("imu.max_gap", p.max_imu_gap);
  k.NonNegative("imu.acc_range", p.imu_acc_range);
  k.NonNegative("imu.gyro_range", p.imu_gyro_range);
  k.Positive("init.duration", p.init.duration);
  k.Positive("init.max_acc_std", p.init.max_acc_std);
  k.Positive("init.max_gyro_std", p.init.max_gyro_std);
  k.Positive("init.gravity_tolerance", p.init.gravity_tolerance);
  k.Within("init.max_duration", p.init.max_duration, 0.0, 600.0);
  k.Positive("init.onset_sigma", p.init.onset_sigma);
}

void CheckMappingRanges(const RangeCheck& k, const OdometryParams& p) {
  k.AtLeast("preprocess.point_stride", p.preprocess.point_stride, 1);
  k.NonNegative("preprocess.max_line_jitter", p.preprocess.max_line_jitter);
  k.NonNegative("preprocess.min_range", p.preprocess.min_range);
  k.Rule("preprocess.max_range", p.preprocess.max_range, "> preprocess.min_range",
         p.preprocess.max_range > p.preprocess.min_range);
  k.Positive("preprocess.voxel_size", p.preprocess.voxel_size);
  k.AtLeast("preprocess.min_neighbors", p.preprocess.min_neighbors, 1);
  k.Within("normals.radii (count)", static_cast<double>(p.normals.radii.size()), 1,
           mapping::kMaxNormalRadii);
  for (double radius : p.normals.radii) k.Positive("normals.radii", radius);
  k.AtLeast("normals.min_neighbors", p.normals.min_neighbors, 3);
  k.Within("normals.max_angle_deg", p.normals.max_angle_deg, 0.0, 180.0);
  k.Within("normals.min_planarity", p.normals.min_planarity, 0.0, 1.0);
  k.Positive("map.voxel_size", p.map.voxel_size);
  // One downsampled scan fills hundreds of voxels; a smaller map forgets while it registers.
  k.AtLeast("map.capacity", p.map.capacity, 1000);
  k.AtLeast("map.num_buckets", p.map.num_buckets, 1);
  k.AtLeast("map.max_points_per_voxel", p.map.max_points_per_voxel, 1);
  k.AtLeast("map.min_points_for_covariance", p.map.min_points_for_covariance, 3);
  k.AtLeast("map.min_point_spacing", p.map.min_point_spacing, 0.0);
  if (p.map.replace_range_ratio != 0.0) {
    k.AtLeast("map.replace_range_ratio", p.map.replace_range_ratio, 1.0);
  }
  k.Within("correspondence.plane_k", p.correspondence.plane_k, 3, mapping::kMaxPlaneNeighbors);
  k.Positive("correspondence.plane_radius", p.correspondence.plane_radius);
  k.Positive("correspondence.plane_max_residual", p.correspondence.plane_max_residual);
  k.Within("correspondence.plane_max_voxel_angle_deg", p.correspondence.plane_max_voxel_angle_deg,
           0.0, 90.0);
  k.Within("correspondence.range_sigma", p.correspondence.range_sigma, 0.0, 1.0);
}

void CheckEstimatorRanges(const RangeCheck& k, const EstimatorParams& e) {
  k.AtLeast("estimator.window_size", e.window_size, 1);
  k.AtLeast("estimator.outer_iterations", e.outer_iterations, 1);
  k.NonNegative("estimator.reassociation_distance", e.reassociation_distance);
  k.AtLeast("estimator.solver_iterations", e.solver_iterations, 1);
  k.Positive("estimator.gicp_epsilon", e.gicp.epsilon);
  k.NonNegative("estimator.gicp_weight", e.gicp.weight);
  k.NonNegative("estimator.point_to_plane_weight", e.point_to_plane_weight);
  k.NonNegative("estimator.angle_weight", e.angle.weight);
  k.Positive("estimator.gicp_loss.scale", e.gicp_loss.scale);
  k.Positive("estimator.point_to_plane_loss.scale", e.point_to_plane_loss.scale);
  k.Positive("estimator.angle_loss.scale", e.angle_loss.scale);
  k.Positive("estimator.max_point_to_plane_distance", e.max_point_to_plane_distance);
  k.Positive("estimator.max_gicp_distance", e.max_gicp_distance);
  k.Within("estimator.max_normal_angle_deg", e.max_normal_angle_deg, 0.0, 180.0);
  k.AtLeast("estimator.min_correspondences", e.min_correspondences, 1);
  k.Positive("estimator.init_position_sigma", e.init_position_sigma);
  k.Positive("estimator.init_attitude_sigma", e.init_attitude_sigma);
  k.Positive("estimator.init_yaw_sigma", e.init_yaw_sigma);
  k.Positive("estimator.init_velocity_sigma", e.init_velocity_sigma);
  k.Positive("estimator.init_acc_bias_sigma", e.init_acc_bias_sigma);
  k.Positive("estimator.init_gyro_bias_sigma", e.init_gyro_bias_sigma);
  k.Within("estimator.gravity_tilt_sigma", e.gravity_tilt_sigma, 1e-6, 0.5);
}

void CheckDegeneracyAndGuardRanges(const RangeCheck& k, const OdometryParams& p) {
  k.Within("degeneracy.alpha", p.degeneracy.alpha, 0.0, 1.0);
  k.Within("degeneracy.gamma", p.degeneracy.gamma, 0.0, 1.0);
  k.Positive("degeneracy.epsilon", p.degeneracy.epsilon);
  k.Positive("degeneracy.log_decades", p.degeneracy.log_decades);
  k.Within("map_update.tau_global", p.map_update.tau_global, 0.0, 1.0);
  k.Within("map_update.beta", p.map_update.beta, 0.0, 1.0);
  k.Within("map_update.protect_confidence", p.map_update.protect_confidence, 0.0, 1.0);
  k.Within("map_update.protect_margin", p.map_update.protect_margin, 0.0, 1.0);
  k.NonNegative("map_update.max_consecutive_gated", p.max_consecutive_gated);
  k.AtLeast("map_update.trade_max_condition", p.trade_max_condition, 1.0);
  const GuardParams& g = p.guard;
  k.Positive("guard.max_speed", g.max_speed);
  k.Positive("guard.max_acc_bias", g.max_acc_bias);
  k.Positive("guard.max_gyro_bias", g.max_gyro_bias);
  k.Positive("guard.max_jump", g.max_jump);
  k.Positive("guard.max_jump_deg", g.max_jump_deg);
  k.AtLeast("guard.max_solver_failures", g.max_solver_failures, 1);
  k.Positive("guard.reset_imu_gap", g.reset_imu_gap);
  k.Positive("guard.reset_velocity_sigma", g.reset_velocity_sigma);
  k.AtLeast("guard.max_lidar_lost_scans", g.max_lidar_lost_scans, 1);
  k.Positive("guard.max_lidar_gap", g.max_lidar_gap);
  k.Positive("guard.max_clock_offset", g.max_clock_offset);
  k.AtLeast("guard.max_clock_mismatch_scans", g.max_clock_mismatch_scans, 1);
}

// `section`.max_condition and .release_condition of a WeakDirectionParams.
void CheckWeakDirectionRanges(const RangeCheck& k, const std::string& section,
                              const WeakDirectionParams& w) {
  k.Rule(section + ".max_condition", w.max_condition, "finite and > 1",
         std::isfinite(w.max_condition) && w.max_condition > 1.0);
  k.Rule(section + ".release_condition", w.release_condition,
         "in (1, " + section + ".max_condition]",
         w.release_condition > 1.0 && w.release_condition <= w.max_condition);
}

// The keys of unobservable directions and of the map-update policies.
void CheckAdaptationRanges(const RangeCheck& k, const OdometryParams& p) {
  const EstimatorParams& e = p.estimator;
  k.Rule("estimator.gicp_along_normal_planarity", e.gicp_along_normal_planarity, "a number",
         !std::isnan(e.gicp_along_normal_planarity));
  CheckWeakDirectionRanges(k, "weak_directions", e.weak_directions);
  k.Rule(
      "weak_directions.max_noise_share", e.weak_directions.max_noise_share, "finite and >= 0",
      std::isfinite(e.weak_directions.max_noise_share) && e.weak_directions.max_noise_share >= 0.0);
  const ZeroVelocityParams& z = p.zero_velocity;
  k.Positive("zero_velocity.max_acc_std", z.max_acc_std);
  k.Positive("zero_velocity.max_gyro_std", z.max_gyro_std);
  k.Positive("zero_velocity.max_gyro_rate", z.max_gyro_rate);
  k.Positive("zero_velocity.max_gravity_deviation", z.max_gravity_deviation);
  k.Positive("zero_velocity.max_horizontal_deviation", z.max_horizontal_deviation);
  k.Positive("zero_velocity.max_speed", z.max_speed);
  k.AtLeast("zero_velocity.min_samples", z.min_samples, 2);
  k.Positive("zero_velocity.velocity_sigma", z.velocity_sigma);
  k.Within("imu_trust.weak_acc_noise_scale", p.imu_trust.weak_acc_noise_scale, 1e-3, 1.0);
  k.NonNegative("imu_trust.bias_hold_sigma", p.imu_trust.bias_hold_sigma);
  CheckWeakDirectionRanges(k, "imu_trust", p.imu_trust.directions);
  const degeneracy::MapUpdateParams& m = p.map_update;
  k.Positive("map_update.uncertainty_fraction", m.uncertainty_fraction);
  k.Positive("map_update.uncertainty_lever", m.uncertainty_lever);
  k.Rule("map_update.direction_max_condition", m.direction_max_condition, "> 1",
         m.direction_max_condition > 1.0);
  k.Within("map_update.direction_max_normal_cos", m.direction_max_normal_cos, 0.0, 1.0);
}

// Every value range-checked at load, so a bad one is named with its file and key before
// the run starts, not by a module after the first scan.
void CheckRanges(const std::string& file, const Config& c) {
  const RangeCheck k(file);
  CheckInputAndImuRanges(k, c);
  CheckMappingRanges(k, c.odometry);
  CheckEstimatorRanges(k, c.odometry.estimator);
  CheckDegeneracyAndGuardRanges(k, c.odometry);
  CheckAdaptationRanges(k, c.odometry);
}

Config FromReader(YamlReader& r, bool require_sensor_keys) {
  Config c;
  r.Read("name", &c.name);
  r.Read("threads", &c.odometry.threads);
  ReadInput(r, &c.input);
  ReadLidarOnly(r, &c);
  ReadTransform(r, "extrinsics.imu_lidar", &c.odometry.T_imu_lidar);
  ReadTransform(r, "extrinsics.imu_gt", &c.T_imu_gt);
  c.has_imu_gt = r.Has("extrinsics.imu_gt.translation") && r.Has("extrinsics.imu_gt.rotation");
  ReadImu(r, &c.odometry);
  ReadImuTrust(r, &c.odometry.imu_trust);
  ReadMapping(r, &c.odometry);
  ReadEstimator(r, &c.odometry);
  ReadDegeneracy(r, &c.odometry);
  c.odometry.map_update.voxel_size = c.odometry.map.voxel_size;
  ReadGuard(r, &c.odometry.guard);
  r.CheckAllKeysUsed();
  // After the unknown keys: a misspelt key is named as such, not as the required one missed.
  if (require_sensor_keys) RequireKeys(r, c.odometry.lidar_only.enabled);
  CheckRanges(r.name(), c);
  ApplyMode(c.odometry.estimator.mode, &c.odometry);
  return c;
}

}  // namespace

Mode ParseMode(const std::string& name) {
  if (name == "baseline") return Mode::kBaseline;
  if (name == "angle") return Mode::kAngle;
  if (name == "full") return Mode::kFull;
  throw ConfigError("unknown mode '" + name + "', expected baseline, angle or full");
}

const std::vector<std::string>& SensorKeys() {
  static const std::vector<std::string> keys = {
      "input.lidar_topic", "input.imu_topic", "input.imu_acc_unit",
      "extrinsics.imu_lidar.translation", "extrinsics.imu_lidar.rotation"};
  return keys;
}

Config LoadConfig(const std::string& path, bool require_sensor_keys) {
  YamlReader r(path);
  return FromReader(r, require_sensor_keys);
}

Config ParseConfig(const std::string& text, const std::string& name, bool require_sensor_keys) {
  YamlReader r(text, name);
  return FromReader(r, require_sensor_keys);
}

}  // namespace ealio::lio
