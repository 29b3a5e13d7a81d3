// ealio_registration_bias: how far the LiDAR registration moves a scan that starts at its true
// pose, against a map laid at the true poses. On consistent simulated data an unbiased
// registration stays there; a mean offset that is not zero is a bias of the matching itself
// (the scene's or the sensor's pattern), which odometry integrates into drift.
//
//   ealio_registration_bias --sequence DIR --config C [--mode baseline] [--window 10]
//                           [--start 60] [--every 15]
//
// DIR is a simulated sequence (sequence.bag, ground_truth.tum in the config's imu_gt frame).
// Every scan is motion-corrected with the ground truth. Scan k (from --start, every --every)
// is registered from its true pose (SlidingWindowEstimator::RegisterAt, the LiDAR alone)
// against a map of the --window scans before it at their true poses; the offset of the
// result is printed per scan (rotation vector in deg and translation in m, both in the IMU
// frame) with the mean and standard deviation over the scans. --breakdown also splits the
// point-to-plane matches at the truth by where they lie (below or above the LiDAR, a plane
// facing up/down or sideways, five range bands) and prints the rotation each group alone would
// move the scan by (-H^-1 g of the summed matches' Hessian H and this group's gradient g):
// the groups that carry the bias. --information prints, per measured scan, what the LiDAR
// terms at the truth know of the position: the singular values of their translation block (m^-2,
// with the config's degeneracy.hessian_* choice of residuals) and the weakest direction. In a
// uniform tunnel the weakest should carry next to nothing.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <deque>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gflags/gflags.h>

#include "apps/flags.h"
#include "core/so3.h"
#include "degeneracy/degeneracy_score.h"
#include "eval/pose_track.h"
#include "io/bag_reader.h"
#include "io/trajectory.h"
#include "lio/config.h"
#include "lio/scan_preparation.h"
#include "lio/sliding_window.h"
#include "mapping/correspondence.h"
#include "mapping/preprocess.h"
#include "mapping/voxel_map.h"

DEFINE_string(sequence, "", "simulated sequence folder (sequence.bag, ground_truth.tum)");
DEFINE_string(config, "", "odometry configuration of the sequence's rig");
DEFINE_string(mode, "baseline", "baseline, angle or full: the residuals the registration uses");
DEFINE_int32(window, 10, "scans before each measured one whose points make its map");
DEFINE_int32(start, 60, "first scan measured");
DEFINE_int32(every, 15, "scans between two measured ones");
DEFINE_bool(breakdown, false, "split the point-to-plane pull at the truth by region");
DEFINE_bool(information, false, "print the LiDAR's position information at the truth per scan");
DEFINE_double(start_offset, 0.0,
              "m: each registration starts this far from the truth along the body's x axis, "
              "so the offsets show where the LiDAR pulls a wrong pose (0: from the truth)");
DEFINE_double(max_tilt_bias_deg, -1.0,
              ">= 0: exit 1 if the mean roll or pitch offset exceeds this (a regression gate)");

namespace {

namespace io = ealio::io;
namespace lio = ealio::lio;
using ealio::StampedPose;

// T_world_gt at time t of the ground truth (its first or last pose outside its span).
Eigen::Isometry3d PoseAt(ealio::eval::PoseTrack* truth, double t) {
  return truth->At(std::clamp(t, truth->start_time(), truth->end_time())).Transform();
}

// The scan's points moved to the LiDAR frame at its end by the true motion, less those the
// odometry drops as rough along their lines (preprocess.max_line_jitter).
std::vector<Eigen::Vector3d> CorrectedPoints(const ealio::LidarScan& scan,
                                             ealio::eval::PoseTrack* truth,
                                             const Eigen::Isometry3d& T_gt_lidar,
                                             double max_line_jitter) {
  const Eigen::Isometry3d T_end_inv = (PoseAt(truth, scan.time_end) * T_gt_lidar).inverse();
  std::vector<Eigen::Vector3d> out;
  out.reserve(scan.points.size());
  for (const ealio::LidarPoint& p : scan.points) {
    const Eigen::Isometry3d T = T_end_inv * PoseAt(truth, p.time) * T_gt_lidar;
    out.push_back(T * p.p_lidar.cast<double>());
  }
  if (max_line_jitter > 0.0) ealio::mapping::DropRoughAlongLines(scan, max_line_jitter, &out);
  return out;
}

struct Offsets {
  std::vector<Eigen::Matrix<double, 6, 1>> rows;  // rotation (deg), translation (m)

  Eigen::Matrix<double, 6, 1> Mean() const {
    Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
    for (const auto& r : rows) mean += r;
    return mean / static_cast<double>(rows.size());
  }

  void Print() const {
    const Eigen::Matrix<double, 6, 1> mean = Mean();
    Eigen::Matrix<double, 6, 1> var = Eigen::Matrix<double, 6, 1>::Zero();
    for (const auto& r : rows) var += (r - mean).cwiseAbs2();
    var /= static_cast<double>(std::max<std::size_t>(rows.size() - 1, 1));
    const Eigen::Matrix<double, 6, 1> sd = var.cwiseSqrt();
    std::printf(
        "mean over %zu scans: rotation %+.4f %+.4f %+.4f deg, translation %+.4f %+.4f "
        "%+.4f m\n",
        rows.size(), mean(0), mean(1), mean(2), mean(3), mean(4), mean(5));
    std::printf("standard deviation:  rotation %.4f %.4f %.4f deg, translation %.4f %.4f %.4f m\n",
                sd(0), sd(1), sd(2), sd(3), sd(4), sd(5));
  }
};

// The point-to-plane matches at the true pose, summed per region: their rotation gradient and
// Hessian (body frame, right perturbation), with the estimator's weight.
class PullByRegion {
 public:
  static constexpr int kBands = 5;  // range: < 5, < 10, < 20, < 40, beyond, m
  static constexpr int kRegions = 4 * kBands;

  void Add(const lio::BodyScan& scan, const ealio::mapping::VoxelMap& map,
           const Eigen::Isometry3d& T_true, const lio::OdometryParams& params) {
    const ealio::mapping::CorrespondenceSearch search(map, params.correspondence);
    const Eigen::Vector3d viewpoint = T_true * scan.sensor_origin;
    const double w2 =
        params.estimator.point_to_plane_weight * params.estimator.point_to_plane_weight;
    for (const Eigen::Vector3d& p : scan.points) {
      const Eigen::Vector3d p_world = T_true * p;
      ealio::mapping::PlaneTarget plane;
      if (!search.FindPlane(p_world, viewpoint, &plane)) continue;
      const double d = plane.SignedDistance(p_world);
      if (std::abs(d) > params.estimator.max_point_to_plane_distance) continue;
      const Eigen::Vector3d J = p.cross(T_true.linear().transpose() * plane.normal);
      const int r = Region(p_world.z() > viewpoint.z(), std::abs(plane.normal.z()) > 0.7,
                           (p - scan.sensor_origin).norm());
      gradient_.col(r) += w2 * d * J;
      ++count_[r];
      hessian_ += w2 * J * J.transpose();
    }
  }

  void Print() const {
    static const char* const kBandNames[kBands] = {"0-5 m", "5-10 m", "10-20 m", "20-40 m",
                                                   "40+ m"};
    const Eigen::Matrix3d H_inv = hessian_.inverse();
    std::printf("point-to-plane pull at the truth (rotation each group alone implies, deg):\n");
    for (int r = 0; r < kRegions; ++r) {
      const Eigen::Vector3d step = -H_inv * gradient_.col(r) * 180.0 / M_PI;
      std::printf("  %-5s %-15s %-7s %7d matches: %+.4f %+.4f %+.4f\n",
                  r / (2 * kBands) ? "above" : "below",
                  (r / kBands) % 2 ? "facing up/down" : "facing sideways", kBandNames[r % kBands],
                  count_[r], step(0), step(1), step(2));
    }
  }

 private:
  static int Region(bool above, bool horizontal, double range) {
    const int band = range < 5 ? 0 : range < 10 ? 1 : range < 20 ? 2 : range < 40 ? 3 : 4;
    return (above ? 2 * kBands : 0) + (horizontal ? kBands : 0) + band;
  }

  Eigen::Matrix<double, 3, kRegions> gradient_ = Eigen::Matrix<double, 3, kRegions>::Zero();
  std::array<int, kRegions> count_{};
  Eigen::Matrix3d hessian_ = Eigen::Matrix3d::Zero();
};

// The singular values (descending) of the LiDAR terms' translation block at the truth and its
// weakest direction (world frame), as the degeneracy stage reads them: the position
// information a scan's matches carry.
void PrintPositionInformation(const lio::SlidingWindowEstimator& estimator,
                              const lio::BodyScan& scan, const ealio::mapping::VoxelMap& map,
                              const Eigen::Isometry3d& T_true, double epsilon) {
  const lio::SolveReport terms = estimator.LidarTermsAt(scan, map, T_true);
  const ealio::degeneracy::BlockConditioning block =
      ealio::degeneracy::AnalyzeBlock(terms.hessian.hessian.topLeftCorner<3, 3>(), epsilon);
  const Eigen::Vector3d& l = block.singular_values;
  const Eigen::Vector3d& weak = block.weakest_direction;
  std::printf("  position information %.0f %.0f %.0f m^-2, weakest along %+.3f %+.3f %+.3f\n", l(0),
              l(1), l(2), weak(0), weak(1), weak(2));
}

int Run() {
  if (FLAGS_sequence.empty() || FLAGS_config.empty()) {
    throw std::invalid_argument("--sequence and --config are required");
  }
  if (FLAGS_window < 1 || FLAGS_every < 1 || FLAGS_start < FLAGS_window) {
    throw std::invalid_argument("--window and --every must be >= 1, --start >= --window");
  }
  lio::Config config = lio::LoadConfig(FLAGS_config);
  lio::ApplyMode(lio::ParseMode(FLAGS_mode), &config.odometry);
  const Eigen::Isometry3d& T_imu_lidar = config.odometry.T_imu_lidar;
  const Eigen::Isometry3d T_gt_lidar = config.T_imu_gt.inverse() * T_imu_lidar;
  const std::vector<StampedPose> truth_poses = io::ReadTum(FLAGS_sequence + "/ground_truth.tum");
  if (truth_poses.size() < 2) throw std::runtime_error("the ground truth has fewer than 2 poses");
  ealio::eval::PoseTrack truth(truth_poses);
  const lio::ScanPreparation prep(config.odometry.preprocess, config.odometry.normals, T_imu_lidar);
  const lio::SlidingWindowEstimator estimator(config.odometry);
  const bool normals = config.odometry.estimator.mode != lio::Mode::kBaseline;

  io::BagReaderParams input = config.input;
  input.imu_topic.clear();
  input.gt_topic.clear();
  io::BagReader reader(FLAGS_sequence + "/sequence.bag", input);
  // The last scans' points, world frame, and where each scan was measured from.
  std::deque<std::pair<std::vector<Eigen::Vector3d>, Eigen::Vector3d>> recent;
  Offsets offsets;
  PullByRegion pull;
  io::BagMessage msg;
  for (int k = 0; reader.Next(&msg);) {
    if (msg.kind != io::BagMessageKind::kLidar) continue;
    const lio::PreparedScan scan = prep.Prepare(
        msg.scan.time_end,
        CorrectedPoints(msg.scan, &truth, T_gt_lidar, config.odometry.preprocess.max_line_jitter),
        normals);
    const Eigen::Isometry3d T_true =
        PoseAt(&truth, msg.scan.time_end) * T_gt_lidar * T_imu_lidar.inverse();
    if (k >= FLAGS_start && (k - FLAGS_start) % FLAGS_every == 0) {
      ealio::mapping::VoxelMap map(lio::MapParams(config.odometry));
      for (const auto& [points, origin] : recent) {
        map.Insert(points, origin, ealio::mapping::RangeTrade::kRefused);
      }
      if (FLAGS_breakdown) pull.Add(scan.body, map, T_true, config.odometry);
      if (FLAGS_information) {
        PrintPositionInformation(estimator, scan.body, map, T_true,
                                 config.odometry.degeneracy.epsilon);
      }
      Eigen::Isometry3d T = T_true * Eigen::Translation3d(FLAGS_start_offset, 0.0, 0.0);
      const lio::SolveReport r = estimator.RegisterAt(scan.body, map, 10, &T);
      const Eigen::Isometry3d D = T_true.inverse() * T;
      Eigen::Matrix<double, 6, 1> row;
      row << ealio::so3::Log(Eigen::Matrix3d(D.linear())) * 180.0 / M_PI, D.translation();
      std::printf(
          "scan %5d: %5d point-to-plane, %5d GICP: rotation %+.4f %+.4f %+.4f deg, "
          "translation %+.4f %+.4f %+.4f m\n",
          k, r.point_to_plane, r.gicp, row(0), row(1), row(2), row(3), row(4), row(5));
      if (r.lidar_used) offsets.rows.push_back(row);
    }
    std::vector<Eigen::Vector3d> world;
    world.reserve(scan.map_points.size());
    for (const Eigen::Vector3d& p : scan.map_points) world.push_back(T_true * p);
    recent.emplace_back(std::move(world), T_true * scan.body.sensor_origin);
    if (static_cast<int>(recent.size()) > FLAGS_window) recent.pop_front();
    ++k;
  }
  if (offsets.rows.empty()) throw std::runtime_error("no scan was registered");
  offsets.Print();
  if (FLAGS_breakdown) pull.Print();
  const Eigen::Matrix<double, 6, 1> mean = offsets.Mean();
  if (FLAGS_max_tilt_bias_deg >= 0.0 &&
      std::max(std::abs(mean(0)), std::abs(mean(1))) > FLAGS_max_tilt_bias_deg) {
    std::fprintf(stderr, "ealio_registration_bias: a tilt bias of %.4f / %.4f deg exceeds %.4f\n",
                 mean(0), mean(1), FLAGS_max_tilt_bias_deg);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ealio::apps::ParseFlags(&argc, &argv,
                          "the registration's bias at the truth on a simulated sequence\n"
                          "  ealio_registration_bias --sequence DIR --config C [--window 10]",
                          __FILE__);
  try {
    return Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ealio_registration_bias: %s\n", e.what());
    return 1;
  }
}
