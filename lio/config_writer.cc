#include "lio/config_writer.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace ealio::lio {
namespace {

// Writes the keys in the reader's vocabulary; choices are written as their names.
class Writer {
 public:
  void Put(const std::string& key, double v) { Add(key, YamlNumber(v)); }
  void Put(const std::string& key, int v) { Add(key, std::to_string(v)); }
  void Put(const std::string& key, bool v) { Add(key, v ? "true" : "false"); }
  void Put(const std::string& key, const std::string& v) { Add(key, YamlString(v)); }
  void Put(const std::string& key, const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : ", ") + YamlNumber(x);
    Add(key, "[" + s + "]");
  }
  void Put(const std::string& key, const Eigen::Vector3d& v) {
    Put(key, std::vector<double>{v.x(), v.y(), v.z()});
  }
  void Choice(const std::string& key, const std::string& name) { Add(key, name); }
  void Transform(const std::string& key, const Eigen::Isometry3d& T) {
    Put(key + ".translation", Eigen::Vector3d(T.translation()));
    const Eigen::Quaterniond q(T.linear());
    Put(key + ".rotation", std::vector<double>{q.x(), q.y(), q.z(), q.w()});
  }
  void Loss(const std::string& key, const factors::LossParams& loss) {
    Choice(key + ".type", loss.type == factors::LossType::kHuber    ? "huber"
                          : loss.type == factors::LossType::kCauchy ? "cauchy"
                                                                    : "none");
    Put(key + ".scale", loss.scale);
  }
  std::vector<ConfigEntry> entries;

 private:
  void Add(const std::string& key, const std::string& value) {
    entries.push_back({key, value, ""});
  }
};

void WriteInput(const io::BagReaderParams& in, bool lidar_only, Writer* w) {
  w->Put("input.lidar_topic", in.lidar_topic);
  w->Choice("input.lidar_format",
            in.lidar_format == io::LidarFormat::kLivoxCustom ? "livox" : "pointcloud2");
  w->Choice("input.point_time", io::TimeConventionName(in.cloud.time));
  w->Put("input.point_time_field", in.cloud.time_field);
  w->Put("input.point_time_scale", in.cloud.time_scale);
  w->Put("input.point_time_absolute", in.cloud.time_absolute);
  w->Put("input.imu_topic", in.imu_topic.empty() && lidar_only ? "none" : in.imu_topic);
  w->Choice("input.imu_acc_unit", in.imu_acc_scale == io::kStandardGravity ? "g" : "m/s2");
  w->Put("input.gt_topic", in.gt_topic);
  w->Put("input.start", in.start);
  w->Put("input.duration", in.duration);
  w->Put("input.lidar_time_offset", in.lidar_time_offset);
}

void WriteImu(const OdometryParams& p, Writer* w) {
  w->Put("imu.acc_noise", p.imu.acc_noise);
  w->Put("imu.gyro_noise", p.imu.gyro_noise);
  w->Put("imu.acc_bias_walk", p.imu.acc_bias_walk);
  w->Put("imu.gyro_bias_walk", p.imu.gyro_bias_walk);
  w->Put("imu.gravity", p.imu.gravity);
  w->Put("imu.max_gap", p.max_imu_gap);
  w->Put("imu.acc_range", p.imu_acc_range);
  w->Put("imu.gyro_range", p.imu_gyro_range);
  w->Put("init.duration", p.init.duration);
  w->Put("init.max_acc_std", p.init.max_acc_std);
  w->Put("init.max_gyro_std", p.init.max_gyro_std);
  w->Put("init.gravity_tolerance", p.init.gravity_tolerance);
  w->Put("init.max_duration", p.init.max_duration);
  w->Put("init.onset_sigma", p.init.onset_sigma);
}

void WriteMapping(const OdometryParams& p, Writer* w) {
  w->Put("preprocess.point_stride", p.preprocess.point_stride);
  w->Put("preprocess.max_line_jitter", p.preprocess.max_line_jitter);
  w->Put("preprocess.min_range", p.preprocess.min_range);
  w->Put("preprocess.max_range", p.preprocess.max_range);
  w->Put("preprocess.voxel_size", p.preprocess.voxel_size);
  w->Put("preprocess.min_neighbors", p.preprocess.min_neighbors);
  w->Put("normals.radii", p.normals.radii);
  w->Put("normals.min_neighbors", p.normals.min_neighbors);
  w->Put("normals.max_angle_deg", p.normals.max_angle_deg);
  w->Put("normals.min_planarity", p.normals.min_planarity);
  w->Put("map.voxel_size", p.map.voxel_size);
  w->Put("map.capacity", p.map.capacity);
  w->Put("map.num_buckets", p.map.num_buckets);
  w->Put("map.max_points_per_voxel", p.map.max_points_per_voxel);
  w->Put("map.min_points_for_covariance", p.map.min_points_for_covariance);
  w->Put("map.min_point_spacing", p.map.min_point_spacing);
  w->Put("map.replace_range_ratio", p.map.replace_range_ratio);
  w->Choice("correspondence.gicp_rule",
            p.correspondence.gicp_rule == mapping::GicpTargetRule::kFirstValid ? "first_valid"
                                                                               : "nearest_mean");
  w->Put("correspondence.plane_k", p.correspondence.plane_k);
  w->Put("correspondence.plane_radius", p.correspondence.plane_radius);
  w->Put("correspondence.plane_max_residual", p.correspondence.plane_max_residual);
  w->Put("correspondence.plane_max_voxel_angle_deg", p.correspondence.plane_max_voxel_angle_deg);
  w->Put("correspondence.range_sigma", p.correspondence.range_sigma);
}

void WriteEstimator(const EstimatorParams& e, Writer* w) {
  w->Choice("estimator.mode", ToString(e.mode));
  w->Put("estimator.window_size", e.window_size);
  w->Put("estimator.outer_iterations", e.outer_iterations);
  w->Put("estimator.reassociation_distance", e.reassociation_distance);
  w->Put("estimator.solver_iterations", e.solver_iterations);
  w->Put("estimator.use_gicp", e.use_gicp);
  w->Put("estimator.use_point_to_plane", e.use_point_to_plane);
  w->Put("estimator.gicp_epsilon", e.gicp.epsilon);
  w->Put("estimator.gicp_weight", e.gicp.weight);
  w->Put("estimator.gicp_along_normal_planarity", e.gicp_along_normal_planarity);
  w->Put("estimator.point_to_plane_weight", e.point_to_plane_weight);
  w->Choice("estimator.angle_type",
            e.angle.type == factors::AngleResidualType::kPaperDot ? "paper" : "cross");
  w->Put("estimator.angle_weight", e.angle.weight);
  w->Loss("estimator.gicp_loss", e.gicp_loss);
  w->Loss("estimator.point_to_plane_loss", e.point_to_plane_loss);
  w->Loss("estimator.angle_loss", e.angle_loss);
  w->Put("estimator.max_point_to_plane_distance", e.max_point_to_plane_distance);
  w->Put("estimator.max_gicp_distance", e.max_gicp_distance);
  w->Put("estimator.max_normal_angle_deg", e.max_normal_angle_deg);
  w->Put("estimator.min_correspondences", e.min_correspondences);
  w->Put("estimator.register_start_scans", e.register_start_scans);
  w->Put("estimator.assess_start_scans", e.assess_start_scans);
  w->Put("estimator.init_position_sigma", e.init_position_sigma);
  w->Put("estimator.init_attitude_sigma", e.init_attitude_sigma);
  w->Put("estimator.init_yaw_sigma", e.init_yaw_sigma);
  w->Put("estimator.init_velocity_sigma", e.init_velocity_sigma);
  w->Put("estimator.init_acc_bias_sigma", e.init_acc_bias_sigma);
  w->Put("estimator.init_gyro_bias_sigma", e.init_gyro_bias_sigma);
  w->Put("estimator.estimate_gravity", e.estimate_gravity);
  w->Put("estimator.gravity_tilt_sigma", e.gravity_tilt_sigma);
  w->Put("weak_directions.enabled", e.weak_directions.enabled);
  w->Put("weak_directions.max_condition", e.weak_directions.max_condition);
  w->Put("weak_directions.release_condition", e.weak_directions.release_condition);
  w->Put("weak_directions.max_noise_share", e.weak_directions.max_noise_share);
}

void WriteZeroVelocity(const ZeroVelocityParams& z, Writer* w) {
  w->Put("zero_velocity.enabled", z.enabled);
  w->Put("zero_velocity.max_acc_std", z.max_acc_std);
  w->Put("zero_velocity.max_gyro_std", z.max_gyro_std);
  w->Put("zero_velocity.max_gyro_rate", z.max_gyro_rate);
  w->Put("zero_velocity.max_gravity_deviation", z.max_gravity_deviation);
  w->Put("zero_velocity.max_horizontal_deviation", z.max_horizontal_deviation);
  w->Put("zero_velocity.max_speed", z.max_speed);
  w->Put("zero_velocity.min_samples", z.min_samples);
  w->Put("zero_velocity.velocity_sigma", z.velocity_sigma);
}

const char* PolicyName(degeneracy::GatePolicy p) {
  switch (p) {
    case degeneracy::GatePolicy::kPaper:
      return "paper";
    case degeneracy::GatePolicy::kUncertainty:
      return "uncertainty";
    case degeneracy::GatePolicy::kDirectionAware:
      return "direction_aware";
    case degeneracy::GatePolicy::kUnmapped:
      break;
  }
  return "unmapped";
}

void WriteDegeneracy(const OdometryParams& p, Writer* w) {
  w->Put("degeneracy.alpha", p.degeneracy.alpha);
  w->Put("degeneracy.gamma", p.degeneracy.gamma);
  w->Put("degeneracy.epsilon", p.degeneracy.epsilon);
  w->Choice("degeneracy.score_mapping",
            p.degeneracy.mapping == degeneracy::ScoreMapping::kObservability ? "observability"
            : p.degeneracy.mapping == degeneracy::ScoreMapping::kLiteral     ? "literal"
                                                                             : "log");
  w->Put("degeneracy.log_decades", p.degeneracy.log_decades);
  w->Put("degeneracy.hessian_point_to_plane", p.hessian.use_point_to_plane);
  w->Put("degeneracy.hessian_angle", p.hessian.use_angle);
  w->Put("degeneracy.hessian_gicp", p.hessian.use_gicp);
  w->Put("degeneracy.hessian_apply_loss", p.hessian.apply_loss);
  const degeneracy::MapUpdateParams& m = p.map_update;
  w->Put("map_update.tau_global", m.tau_global);
  w->Put("map_update.beta", m.beta);
  w->Put("map_update.protect_confidence", m.protect_confidence);
  w->Put("map_update.protect_margin", m.protect_margin);
  w->Put("map_update.max_consecutive_gated", p.max_consecutive_gated);
  w->Put("map_update.trade_max_condition", p.trade_max_condition);
  w->Choice("map_update.policy", PolicyName(m.policy));
  w->Put("map_update.uncertainty_fraction", m.uncertainty_fraction);
  w->Put("map_update.uncertainty_lever", m.uncertainty_lever);
  w->Put("map_update.direction_max_condition", m.direction_max_condition);
  w->Put("map_update.direction_max_normal_cos", m.direction_max_normal_cos);
}

void WriteGuard(const GuardParams& g, Writer* w) {
  w->Put("guard.enabled", g.enabled);
  w->Put("guard.max_speed", g.max_speed);
  w->Put("guard.max_acc_bias", g.max_acc_bias);
  w->Put("guard.max_gyro_bias", g.max_gyro_bias);
  w->Put("guard.max_jump", g.max_jump);
  w->Put("guard.max_jump_deg", g.max_jump_deg);
  w->Put("guard.max_solver_failures", g.max_solver_failures);
  w->Put("guard.reset_imu_gap", g.reset_imu_gap);
  w->Put("guard.reset_velocity_sigma", g.reset_velocity_sigma);
  w->Put("guard.max_lidar_lost_scans", g.max_lidar_lost_scans);
  w->Put("guard.max_lidar_gap", g.max_lidar_gap);
  w->Put("guard.max_clock_offset", g.max_clock_offset);
  w->Put("guard.max_clock_mismatch_scans", g.max_clock_mismatch_scans);
}

void WriteLidarOnly(const LidarOnlyParams& l, Writer* w) {
  w->Put("lidar_only.acceleration_sigma", l.acceleration_sigma);
  w->Put("lidar_only.angular_acceleration_sigma", l.angular_acceleration_sigma);
  w->Put("lidar_only.max_rounds", l.max_rounds);
  w->Put("lidar_only.coarse_scale", l.coarse_scale);
}

void WriteImuTrust(const ImuTrustParams& t, Writer* w) {
  w->Put("imu_trust.weak_acc_noise_scale", t.weak_acc_noise_scale);
  w->Put("imu_trust.bias_hold_sigma", t.bias_hold_sigma);
  w->Put("imu_trust.max_condition", t.directions.max_condition);
  w->Put("imu_trust.release_condition", t.directions.release_condition);
}

// "a.b.c" -> {"a", "b"}: the sections a key sits in.
std::vector<std::string> Sections(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  parts.pop_back();
  return parts;
}

std::string Leaf(const std::string& key) { return key.substr(key.rfind('.') + 1); }

}  // namespace

std::string YamlString(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::string YamlNumber(double v) {
  char text[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof(text), "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

std::vector<ConfigEntry> ConfigEntries(const Config& c) {
  Writer w;
  w.Put("name", c.name);
  w.Put("threads", c.odometry.threads);
  WriteInput(c.input, c.odometry.lidar_only.enabled, &w);
  w.Transform("extrinsics.imu_lidar", c.odometry.T_imu_lidar);
  w.Transform("extrinsics.imu_gt", c.T_imu_gt);
  WriteImu(c.odometry, &w);
  WriteMapping(c.odometry, &w);
  WriteEstimator(c.odometry.estimator, &w);
  WriteZeroVelocity(c.odometry.zero_velocity, &w);
  WriteDegeneracy(c.odometry, &w);
  WriteGuard(c.odometry.guard, &w);
  WriteLidarOnly(c.odometry.lidar_only, &w);
  WriteImuTrust(c.odometry.imu_trust, &w);
  return w.entries;
}

std::string ConfigYaml(const std::vector<ConfigEntry>& entries,
                       const std::vector<std::string>& header) {
  std::ostringstream out;
  for (const std::string& line : header) out << (line.empty() ? "#" : "# " + line) << "\n";
  std::vector<std::string> open;  // the sections of the key before
  for (const ConfigEntry& e : entries) {
    const std::vector<std::string> sections = Sections(e.key);
    size_t shared = 0;
    while (shared < open.size() && shared < sections.size() && open[shared] == sections[shared]) {
      ++shared;
    }
    if (shared == 0 && !sections.empty() && sections != open) out << "\n";
    for (size_t i = shared; i < sections.size(); ++i) {
      out << std::string(2 * i, ' ') << sections[i] << ":\n";
    }
    open = sections;
    std::string line = std::string(2 * sections.size(), ' ') + Leaf(e.key) + ": " + e.value;
    if (!e.comment.empty())
      line += std::string(line.size() < 40 ? 40 - line.size() : 1, ' ') + "# " + e.comment;
    out << line << "\n";
  }
  return out.str();
}

}  // namespace ealio::lio
