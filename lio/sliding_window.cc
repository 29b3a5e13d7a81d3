#include "lio/sliding_window.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ceres/ceres.h>
#include <Eigen/Eigenvalues>

#include "core/pose.h"
#include "factors/marginalization_info.h"
#include "factors/point_factor.h"
#include "factors/point_to_plane_factor.h"

namespace ealio::lio {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

ceres::Problem::Options BorrowingProblemOptions() {
  // Factors outlive a single problem (the prior, the summaries, the IMU factors), so the
  // estimator owns every cost function, loss and manifold itself.
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return options;
}

void WriteState(const NavState& s, double* pose, double* speed_bias) {
  SetPose(s.p_world_imu, s.q_world_imu, pose);
  Eigen::Map<Eigen::Matrix<double, 9, 1>> sb(speed_bias);
  sb << s.v_world, s.bias_acc, s.bias_gyro;
}

// An upper bound on how far the pose change from `before` to `after` moves a point within
// `radius` of the body origin: |dt| + |dR| radius.
double MaxPointShift(const double* before, const double* after, double radius) {
  const double angle = PoseRotation(before).angularDistance(PoseRotation(after));
  return (PosePosition(after) - PosePosition(before)).norm() + angle * radius;
}

// How far from the body the scan reaches (for MaxPointShift).
double ScanRadius(const BodyScan& scan) {
  double radius = 0.0;
  for (const Eigen::Vector3d& p : scan.points) radius = std::max(radius, p.norm());
  return radius;
}

void SetPoseFrom(const Eigen::Isometry3d& T, double* pose) {
  SetPose(T.translation(), Eigen::Quaterniond(T.linear()).normalized(), pose);
}

// Scan points per chunk of the parallel association (about 150 us of searches).
constexpr std::size_t kPointsPerChunk = 128;

}  // namespace

NavState ToNavState(double time, const double* pose, const double* speed_bias) {
  NavState s;
  s.time = time;
  s.p_world_imu = PosePosition(pose);
  s.q_world_imu = PoseRotation(pose).normalized();
  s.v_world = Eigen::Map<const Eigen::Vector3d>(speed_bias);
  s.bias_acc = Eigen::Map<const Eigen::Vector3d>(speed_bias + 3);
  s.bias_gyro = Eigen::Map<const Eigen::Vector3d>(speed_bias + 6);
  return s;
}

// The LiDAR terms of one association round and the Ceres blocks made of them.
struct SlidingWindowEstimator::LidarTerms {
  std::vector<factors::GicpTerm> gicp;
  std::vector<factors::PointToPlaneTerm> point_to_plane;
  std::vector<factors::AngleTerm> angle;
  std::vector<factors::AngleCrossTerm> angle_cross;
  // The sum of the point-to-plane terms' information that their fits' range noise alone
  // would give, translation block (SolveReport::noise_share).
  Eigen::Matrix3d noise_information = Eigen::Matrix3d::Zero();
  // And the information they give, translation block (sum of w^2 n n^T, without a robust
  // loss's weights).
  Eigen::Matrix3d plane_information = Eigen::Matrix3d::Zero();

  struct Block {
    std::unique_ptr<ceres::CostFunction> cost;
    std::unique_ptr<ceres::LossFunction> loss;
  };
  std::vector<Block> blocks;
  factors::LidarResidualBlocks ids;
  // Shared by every block above; set before each solve (lio/weak_directions.h).
  std::shared_ptr<factors::TranslationMask> mask = std::make_shared<factors::TranslationMask>();

  // The correspondences that constrain the position: an angle residual shares its point with
  // a point-to-plane one and says nothing about translation, so it does not make a match
  // count. (Counting it let a scan of a one-scan map register on 48 planes in `angle` mode,
  // which the baseline leaves to the IMU: a 0.4 deg tilt the sparse corridor never lost.)
  int position_count() const { return static_cast<int>(gicp.size() + point_to_plane.size()); }

  // Every term as a residual block on `pose`, the blocks of a previous solve dropped.
  void AddAllTo(ceres::Problem* problem, double* pose, const EstimatorParams& e) {
    blocks.clear();
    ids = {};
    AddTo(problem, pose, gicp, e.gicp_loss, &ids.gicp);
    AddTo(problem, pose, point_to_plane, e.point_to_plane_loss, &ids.point_to_plane);
    AddTo(problem, pose, angle, e.angle_loss, &ids.angle);
    AddTo(problem, pose, angle_cross, e.angle_loss, &ids.angle);
  }

  // The problem of these terms alone on `pose` (no IMU, no window).
  void MakePoseOnlyProblem(ceres::Problem* problem, double* pose, ceres::Manifold* manifold,
                           const EstimatorParams& e) {
    problem->AddParameterBlock(pose, kPoseSize, manifold);
    AddAllTo(problem, pose, e);
  }

  // The correspondence counts of a report.
  void CountInto(SolveReport* report) const {
    report->gicp = static_cast<int>(gicp.size());
    report->point_to_plane = static_cast<int>(point_to_plane.size());
    report->angle = static_cast<int>(angle.size() + angle_cross.size());
  }

  // With no robust loss, the points of a type share batched residual blocks (Ceres' per-block
  // overhead dominates at thousands of points; bench/factors_benchmark.cc finds blocks of 256
  // fastest, as one block of thousands falls out of cache); a loss needs a block per point.
  static constexpr size_t kBatchSize = 256;
  template <class Term>
  void AddTo(ceres::Problem* problem, double* pose, const std::vector<Term>& terms,
             const factors::LossParams& loss, std::vector<ceres::ResidualBlockId>* out) {
    if (terms.empty()) return;
    if (loss.type == factors::LossType::kNone) {
      for (auto& cost : factors::MakeBatchFactors(terms, kBatchSize, mask)) {
        blocks.push_back({std::move(cost), nullptr});
        out->push_back(problem->AddResidualBlock(blocks.back().cost.get(), nullptr, pose));
      }
      return;
    }
    for (const Term& term : terms) {
      blocks.push_back({std::make_unique<factors::PointFactor<Term>>(term, mask),
                        std::unique_ptr<ceres::LossFunction>(factors::MakeLoss(loss))});
      out->push_back(
          problem->AddResidualBlock(blocks.back().cost.get(), blocks.back().loss.get(), pose));
    }
  }
};

// One scan point's map targets from its last search, and where the point was then.
struct SlidingWindowEstimator::PointMatch {
  bool searched = false;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  mapping::GicpTarget gicp;
  mapping::PlaneTarget plane;
};

SlidingWindowEstimator::SlidingWindowEstimator(const OdometryParams& params, ThreadPool* pool)
    : params_(params), pool_(pool) {
  if (params_.estimator.window_size < 1) {
    throw std::invalid_argument("estimator.window_size must be at least 1");
  }
  if (!(params_.estimator.reassociation_distance >= 0.0) ||
      !std::isfinite(params_.estimator.reassociation_distance)) {
    throw std::invalid_argument("estimator.reassociation_distance must be finite and >= 0");
  }
  Validate(params_.estimator.weak_directions);
  Validate(params_.zero_velocity);
  if (std::isnan(params_.estimator.gicp_along_normal_planarity)) {
    throw std::invalid_argument("estimator.gicp_along_normal_planarity must be a number");
  }
}

SlidingWindowEstimator::~SlidingWindowEstimator() = default;

void SlidingWindowEstimator::Initialize(const NavState& state) {
  Restart(state, params_.estimator.init_velocity_sigma);
}

void SlidingWindowEstimator::Restart(const NavState& state, double velocity_sigma) {
  window_.clear();
  unsummarized_.reset();
  masked_directions_.clear();
  State& s = window_.emplace_back();
  s.time = state.time;
  WriteState(state, s.pose, s.speed_bias);

  const EstimatorParams& e = params_.estimator;
  Eigen::Matrix<double, 15, 1> sigma;
  sigma << Eigen::Vector3d::Constant(e.init_position_sigma), e.init_attitude_sigma,
      e.init_attitude_sigma, e.init_yaw_sigma, Eigen::Vector3d::Constant(velocity_sigma),
      Eigen::Vector3d::Constant(e.init_acc_bias_sigma),
      Eigen::Vector3d::Constant(e.init_gyro_bias_sigma);
  std::vector<factors::KeptBlock> blocks = {
      {s.pose, kPoseSize, kPoseTangent, &pose_manifold_, {s.pose, s.pose + kPoseSize}},
      {s.speed_bias,
       kSpeedBiasSize,
       kSpeedBiasSize,
       nullptr,
       {s.speed_bias, s.speed_bias + kSpeedBiasSize}}};
  Eigen::VectorXd information = sigma.cwiseInverse();
  if (e.estimate_gravity) {
    // The tilt keeps its estimate through a restart; its prior is the initial one again.
    blocks.push_back({gravity_tilt_,
                      factors::kGravityTiltSize,
                      factors::kGravityTiltSize,
                      nullptr,
                      {gravity_tilt_, gravity_tilt_ + factors::kGravityTiltSize}});
    information.conservativeResize(15 + factors::kGravityTiltSize);
    information.tail<factors::kGravityTiltSize>().setConstant(1.0 / e.gravity_tilt_sigma);
  }
  prior_ = std::make_unique<factors::MarginalizationFactor>(
      std::move(blocks), Eigen::MatrixXd(information.asDiagonal()),
      Eigen::VectorXd::Zero(information.size()));
}

Eigen::Vector3d SlidingWindowEstimator::Gravity() const {
  if (!params_.estimator.estimate_gravity) return GravityVector(params_.imu.gravity);
  return TiltedGravity(Eigen::Vector2d(gravity_tilt_[0], gravity_tilt_[1]), params_.imu.gravity);
}

std::vector<double*> SlidingWindowEstimator::ImuBlocks(State* a, State* b) {
  std::vector<double*> blocks = {a->pose, a->speed_bias, b->pose, b->speed_bias};
  if (params_.estimator.estimate_gravity) blocks.push_back(gravity_tilt_);
  return blocks;
}

NavState SlidingWindowEstimator::Latest() const {
  if (window_.empty()) throw std::logic_error("SlidingWindowEstimator: not initialised");
  const State& s = window_.back();
  return ToNavState(s.time, s.pose, s.speed_bias);
}

SolveReport SlidingWindowEstimator::AddScan(const Preintegration& preintegration,
                                            const NavState& predicted, const BodyScan& scan,
                                            const mapping::VoxelMap& map, bool still,
                                            bool use_lidar,
                                            const std::vector<Eigen::Vector3d>& hold_bias_along) {
  SolveReport report =
      SolveScan(preintegration, predicted, scan, map, still, use_lidar, hold_bias_along);
  report.marginalize_ms += Marginalize();
  return report;
}

double SlidingWindowEstimator::Marginalize() {
  const auto t0 = std::chrono::steady_clock::now();
  if (unsummarized_) SummarizeLidar(&window_.back(), *unsummarized_);
  unsummarized_.reset();
  MarginalizeOldest();
  return MsSince(t0);
}

SolveReport SlidingWindowEstimator::SolveScan(const Preintegration& preintegration,
                                              const NavState& predicted, const BodyScan& scan,
                                              const mapping::VoxelMap& map, bool still,
                                              bool use_lidar,
                                              const std::vector<Eigen::Vector3d>& hold_bias_along) {
  if (window_.empty()) throw std::logic_error("SlidingWindowEstimator: not initialised");
  State& s = window_.emplace_back();
  s.time = scan.time;
  WriteState(predicted, s.pose, s.speed_bias);
  s.imu_from_previous = std::make_unique<factors::ImuFactor>(
      preintegration, factors::ImuFactorParams{},
      params_.estimator.estimate_gravity ? factors::ImuFactor::Gravity::kEstimated
                                         : factors::ImuFactor::Gravity::kFixed);
  if (still) {
    s.zero_velocity =
        std::make_unique<factors::ZeroVelocityFactor>(params_.zero_velocity.velocity_sigma);
  }
  if (!hold_bias_along.empty()) {
    s.bias_hold = std::make_unique<factors::BiasHoldFactor>(hold_bias_along, predicted.bias_acc,
                                                            params_.imu_trust.bias_hold_sigma);
  }

  SolveReport report;
  std::unique_ptr<LidarTerms> terms;
  std::vector<PointMatch> matches(scan.points.size());
  const double scan_radius = ScanRadius(scan);
  const bool lidar = use_lidar && !map.empty();
  const int rounds = lidar ? std::max(1, params_.estimator.outer_iterations) : 1;
  for (int round = 0; round < rounds; ++round) {
    auto t0 = std::chrono::steady_clock::now();
    terms = lidar ? Associate(scan, map, s, &matches) : nullptr;
    report.associate_ms += MsSince(t0);
    if (terms && terms->position_count() < params_.estimator.min_correspondences) terms.reset();
    const bool last = !terms || round + 1 == rounds;
    const bool converged = Solve(&s, terms.get(), last, scan_radius, &report);
    if (last || converged) break;
  }
  report.lidar_used = terms != nullptr;
  if (terms) terms->CountInto(&report);
  masked_directions_ = report.weak_directions;
  // The terms are summarised into the new state by Marginalize().
  unsummarized_ = std::move(terms);
  return report;
}

// The terms of a range of scan points, made on one thread: concatenated in the order of the
// ranges, they are the terms of one pass over the whole scan.
struct SlidingWindowEstimator::TermLists {
  std::vector<factors::GicpTerm> gicp;
  std::vector<factors::PointToPlaneTerm> point_to_plane;
  std::vector<factors::AngleTerm> angle;
  std::vector<factors::AngleCrossTerm> angle_cross;
  Eigen::Matrix3d noise_information = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d plane_information = Eigen::Matrix3d::Zero();

  // In chunk order, so that the sums do not depend on the thread count.
  void AppendTo(LidarTerms* terms) const {
    const auto append = [](const auto& from, auto* to) {
      to->insert(to->end(), from.begin(), from.end());
    };
    append(gicp, &terms->gicp);
    append(point_to_plane, &terms->point_to_plane);
    append(angle, &terms->angle);
    append(angle_cross, &terms->angle_cross);
    terms->noise_information += noise_information;
    terms->plane_information += plane_information;
  }
};

std::unique_ptr<SlidingWindowEstimator::LidarTerms> SlidingWindowEstimator::Associate(
    const BodyScan& scan, const mapping::VoxelMap& map, const State& state,
    std::vector<PointMatch>* matches) const {
  const Eigen::Matrix3d R = PoseRotation(state.pose).normalized().toRotationMatrix();
  const Eigen::Vector3d t = PosePosition(state.pose);
  const mapping::CorrespondenceSearch search(map, params_.correspondence);
  const std::size_t n = scan.points.size();
  std::vector<TermLists> parts(ThreadPool::NumChunks(n, kPointsPerChunk));
  ForChunks(pool_, n, kPointsPerChunk, [&](std::size_t begin, std::size_t end) {
    AssociateRange(scan, search, R, t, begin, end, matches, &parts[begin / kPointsPerChunk]);
  });
  auto terms = std::make_unique<LidarTerms>();
  for (const TermLists& part : parts) part.AppendTo(terms.get());
  return terms;
}

void SlidingWindowEstimator::AssociateRange(const BodyScan& scan,
                                            const mapping::CorrespondenceSearch& search,
                                            const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                            std::size_t begin, std::size_t end,
                                            std::vector<PointMatch>* matches,
                                            TermLists* terms) const {
  const EstimatorParams& e = params_.estimator;
  const bool use_angle = e.mode != Mode::kBaseline;
  const bool want_plane = e.use_point_to_plane || use_angle;
  const Eigen::Vector3d viewpoint = R * scan.sensor_origin + t;
  const double cos_max_angle = std::cos(e.max_normal_angle_deg * M_PI / 180.0);
  const double reuse_d2 = e.reassociation_distance * e.reassociation_distance;
  for (size_t i = begin; i < end; ++i) {
    const Eigen::Vector3d& p = scan.points[i];
    const Eigen::Vector3d p_world = R * p + t;
    PointMatch& m = (*matches)[i];
    if (!m.searched || (p_world - m.p_world).squaredNorm() >= reuse_d2) {
      m.searched = true;
      m.p_world = p_world;
      // Each search resets its target; one not searched for stays invalid, as it was made.
      if (e.use_gicp && scan.has_covariance[i]) search.FindGicpTarget(p_world, &m.gicp);
      if (want_plane) search.FindPlane(p_world, viewpoint, &m.plane);
    }
    try {
      const mapping::GicpTarget& g = m.gicp;
      if (g.valid && (p_world - g.mean).norm() < e.max_gicp_distance) {
        terms->gicp.push_back(g.voxel->planarity >= e.gicp_along_normal_planarity
                                  ? factors::GicpTerm::CreateAlongNormal(p, scan.covariances[i],
                                                                         g.mean, g.covariance,
                                                                         g.voxel->normal, R, e.gicp)
                                  : factors::GicpTerm::Create(p, scan.covariances[i], g.mean,
                                                              g.covariance, R, e.gicp));
      }
      const mapping::PlaneTarget& plane = m.plane;
      if (!plane.valid || std::abs(plane.SignedDistance(p_world)) > e.max_point_to_plane_distance) {
        continue;
      }
      if (e.use_point_to_plane) {
        terms->noise_information +=
            e.point_to_plane_weight * e.point_to_plane_weight * plane.normal_noise;
        terms->plane_information += e.point_to_plane_weight * e.point_to_plane_weight *
                                    plane.normal * plane.normal.transpose();
        terms->point_to_plane.push_back(factors::PointToPlaneTerm::Create(
            p, plane.normal, plane.centroid, e.point_to_plane_weight));
      }
      if (use_angle && scan.stable_normal[i] &&
          std::abs((R * scan.normals[i]).dot(plane.normal)) > cos_max_angle) {
        const factors::AngleGeometry geometry({scan.normals[i], plane.normal}, R, e.angle);
        if (e.angle.type == factors::AngleResidualType::kCross) {
          terms->angle_cross.emplace_back(geometry);
        } else {
          terms->angle.emplace_back(geometry);
        }
      }
    } catch (const std::invalid_argument&) {
      // A degenerate correspondence (singular covariance, zero normal): not used.
    }
  }
}

bool SlidingWindowEstimator::Solve(State* newest, LidarTerms* terms, bool last_round,
                                   double scan_radius, SolveReport* report) {
  auto t0 = std::chrono::steady_clock::now();
  ceres::Problem problem(BorrowingProblemOptions());
  for (State& s : window_) {
    problem.AddParameterBlock(s.pose, kPoseSize, &pose_manifold_);
    problem.AddParameterBlock(s.speed_bias, kSpeedBiasSize);
  }
  if (prior_) problem.AddResidualBlock(prior_.get(), nullptr, prior_->parameter_blocks());
  for (size_t i = 1; i < window_.size(); ++i) {
    State& a = window_[i - 1];
    State& b = window_[i];
    if (b.imu_from_previous) {
      problem.AddResidualBlock(b.imu_from_previous.get(), nullptr, ImuBlocks(&a, &b));
    }
  }
  for (State& s : window_) {
    if (s.lidar_summary) {
      problem.AddResidualBlock(s.lidar_summary.get(), nullptr, s.lidar_summary->parameter_blocks());
    }
    if (s.zero_velocity) problem.AddResidualBlock(s.zero_velocity.get(), nullptr, s.speed_bias);
    if (s.bias_hold) problem.AddResidualBlock(s.bias_hold.get(), nullptr, s.speed_bias);
  }
  const EstimatorParams& e = params_.estimator;
  if (terms) {
    terms->AddAllTo(&problem, newest->pose, e);
    MaskWeakDirections(&problem, newest, terms, report);
  }

  ceres::Solver::Options options;
  // Sparse: each LiDAR row touches 6 of the window's 16 N columns; the dense normal equations
  // spent more time multiplying zeros than the rest of the solve (measured: 2x slower).
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = e.solver_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  const std::vector<double> backup(newest->pose, newest->pose + kPoseSize);
  ceres::Solve(options, &problem, &summary);
  report->iterations += static_cast<int>(summary.iterations.size()) - 1;
  if (!summary.IsSolutionUsable()) {
    report->solver_ok = false;
    std::copy(backup.begin(), backup.end(), newest->pose);
  }
  report->solve_ms += MsSince(t0);
  // Once the solve moves no point as far as the re-association distance, another round
  // would find the same targets: the association has converged.
  const bool converged =
      MaxPointShift(backup.data(), newest->pose, scan_radius) < e.reassociation_distance;

  if (terms && (last_round || converged)) {
    t0 = std::chrono::steady_clock::now();
    // The degeneracy score reads the scene's geometry, not what the mask let through.
    terms->mask->active = false;
    report->hessian =
        factors::ComputeLidarHessian(problem, newest->pose, terms->ids, DegeneracyHessianOptions());
    terms->mask->active = !report->weak_directions.empty();
    report->noise_share = NoiseShare(terms->plane_information, terms->noise_information);
    report->hessian_ms += MsSince(t0);
  }
  return converged;
}

factors::LidarHessianOptions SlidingWindowEstimator::DegeneracyHessianOptions() const {
  const EstimatorParams& e = params_.estimator;
  factors::LidarHessianOptions h = params_.hessian;
  h.use_angle = h.use_angle && e.mode != Mode::kBaseline;
  h.angle_layout = e.angle.type == factors::AngleResidualType::kCross
                       ? factors::AngleResidualLayout::kCross
                       : factors::AngleResidualLayout::kDot;
  h.angle_weight = e.angle.weight;
  return h;
}

SolveReport SlidingWindowEstimator::LidarTermsAt(const BodyScan& scan, const mapping::VoxelMap& map,
                                                 const Eigen::Isometry3d& T_world_body) const {
  SolveReport report;
  if (map.empty()) return report;
  State s;
  s.time = scan.time;
  SetPoseFrom(T_world_body, s.pose);
  std::vector<PointMatch> matches(scan.points.size());
  std::unique_ptr<LidarTerms> terms = Associate(scan, map, s, &matches);
  if (terms->position_count() < params_.estimator.min_correspondences) return report;
  ReportTermsAt(terms.get(), s.pose, &report);
  return report;
}

void SlidingWindowEstimator::ReportTermsAt(LidarTerms* terms, double* pose,
                                           SolveReport* report) const {
  ceres::Problem problem(BorrowingProblemOptions());
  factors::PoseManifold manifold;
  terms->MakePoseOnlyProblem(&problem, pose, &manifold, params_.estimator);
  report->lidar_used = true;
  terms->CountInto(report);
  report->hessian =
      factors::ComputeLidarHessian(problem, pose, terms->ids, DegeneracyHessianOptions());
}

SolveReport SlidingWindowEstimator::RegisterAt(const BodyScan& scan, const mapping::VoxelMap& map,
                                               int max_rounds, Eigen::Isometry3d* T_world_body,
                                               factors::PosePriorFactor* prior) const {
  SolveReport report;
  if (map.empty()) return report;
  State s;
  s.time = scan.time;
  SetPoseFrom(*T_world_body, s.pose);
  const double scan_radius = ScanRadius(scan);
  std::vector<PointMatch> matches(scan.points.size());
  factors::PoseManifold manifold;
  const EstimatorParams& e = params_.estimator;
  std::unique_ptr<LidarTerms> terms;
  for (int round = 0; round < max_rounds; ++round) {
    terms = Associate(scan, map, s, &matches);
    if (terms->position_count() < e.min_correspondences) return SolveReport();
    ceres::Problem problem(BorrowingProblemOptions());
    terms->MakePoseOnlyProblem(&problem, s.pose, &manifold, e);
    if (prior != nullptr) problem.AddResidualBlock(prior, nullptr, s.pose);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;  // one 6-DoF block
    options.max_num_iterations = e.solver_iterations;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    const std::vector<double> backup(s.pose, s.pose + kPoseSize);
    ceres::Solve(options, &problem, &summary);
    report.iterations += static_cast<int>(summary.iterations.size()) - 1;
    if (!summary.IsSolutionUsable()) {
      report.solver_ok = false;
      std::copy(backup.begin(), backup.end(), s.pose);
      break;
    }
    if (MaxPointShift(backup.data(), s.pose, scan_radius) < e.reassociation_distance) break;
  }
  ReportTermsAt(terms.get(), s.pose, &report);
  T_world_body->linear() = PoseRotation(s.pose).normalized().toRotationMatrix();
  T_world_body->translation() = PosePosition(s.pose);
  return report;
}

void SlidingWindowEstimator::MaskWeakDirections(ceres::Problem* problem, State* newest,
                                                LidarTerms* terms, SolveReport* report) const {
  report->weak_directions.clear();
  terms->mask->active = false;
  const WeakDirectionParams& w = params_.estimator.weak_directions;
  if (!w.enabled && !(w.max_noise_share > 0.0)) return;
  if (w.enabled) {
    // Every residual the solve uses, GICP included: what the mask must remove is what they say.
    factors::LidarHessianOptions h;
    h.use_gicp = true;
    h.use_angle = false;  // rotation only: no information on translation
    h.apply_loss = true;
    const factors::LidarHessian H =
        factors::ComputeLidarHessian(*problem, newest->pose, terms->ids, h);
    report->weak_directions =
        WeakTranslationDirections(H.hessian.block<3, 3>(kPos, kPos), masked_directions_, w);
  }
  if (const std::optional<Eigen::Vector3d> d = NoiseWeakDirection(
          terms->plane_information, terms->noise_information, masked_directions_, w)) {
    AddDirection(*d, &report->weak_directions);
  }
  terms->mask->Set(report->weak_directions, PosePosition(newest->pose));
}

void SlidingWindowEstimator::SummarizeLidar(State* newest, const LidarTerms& terms) {
  factors::MarginalizationInfo info;
  info.SetManifold(newest->pose, &pose_manifold_);
  for (const LidarTerms::Block& b : terms.blocks) {
    info.AddResidualBlock(b.cost.get(), b.loss.get(), {newest->pose}, {});
  }
  newest->lidar_summary = info.Marginalize();
}

void SlidingWindowEstimator::MarginalizeOldest() {
  if (static_cast<int>(window_.size()) <= params_.estimator.window_size) return;
  State& old = window_[0];
  State& next = window_[1];
  factors::MarginalizationInfo info;
  for (State& s : window_) info.SetManifold(s.pose, &pose_manifold_);
  if (prior_) {
    const std::vector<double*> blocks = prior_->parameter_blocks();
    std::vector<int> drop;
    for (size_t i = 0; i < blocks.size(); ++i) {
      if (blocks[i] == old.pose || blocks[i] == old.speed_bias) drop.push_back(static_cast<int>(i));
    }
    info.AddResidualBlock(prior_.get(), nullptr, blocks, drop);
  }
  info.AddResidualBlock(next.imu_from_previous.get(), nullptr, ImuBlocks(&old, &next), {0, 1});
  if (old.lidar_summary) {
    info.AddResidualBlock(old.lidar_summary.get(), nullptr, {old.pose}, {0});
  }
  if (old.zero_velocity) {
    info.AddResidualBlock(old.zero_velocity.get(), nullptr, {old.speed_bias}, {0});
  }
  if (old.bias_hold) info.AddResidualBlock(old.bias_hold.get(), nullptr, {old.speed_bias}, {0});
  prior_ = info.Marginalize();
  next.imu_from_previous.reset();
  window_.pop_front();
}

}  // namespace ealio::lio
