// Per-point vs batched LiDAR cost functions at 5,000 points a scan: raw evaluations per second
// (residuals + Jacobians) and a full Ceres solve of a one-pose registration problem.
//
//   build-factors/bench/ealio_factors_benchmark --benchmark_min_time=1
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include "core/pose.h"
#include "core/so3.h"
#include "factors/angle_factor.h"
#include "factors/gicp_factor.h"
#include "factors/point_to_plane_factor.h"
#include "factors/pose_manifold.h"

namespace ealio::factors {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr int kPoints = 5000;

enum class Kind { kGicp, kPointToPlane, kAngle };

// 5,000 points on the six walls of a 10 x 8 x 3 m room seen from a known pose, 2 cm noise.
struct Scan {
  std::vector<Vector3d> p_body, p_world, normal_world;
  Matrix3d R;
  Vector3d t;
};

Scan MakeScan() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  const Vector3d half(5.0, 4.0, 1.5);
  Scan scan;
  scan.R = so3::Exp(Vector3d(0.05, -0.02, 0.4));
  scan.t = Vector3d(0.3, -0.2, 0.1);
  for (int i = 0; i < kPoints; ++i) {
    const int axis = i % 3;
    const double sign = (i / 3) % 2 == 0 ? 1.0 : -1.0;
    Vector3d p(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z());
    p[axis] = sign * half[axis];
    Vector3d n = Vector3d::Zero();
    n[axis] = sign;
    scan.p_world.push_back(p);
    scan.normal_world.push_back(n);
    const Vector3d noisy = p + Vector3d(noise(rng), noise(rng), noise(rng));
    scan.p_body.push_back(scan.R.transpose() * (noisy - scan.t));
  }
  return scan;
}

const Scan& TheScan() {
  static const Scan scan = MakeScan();
  return scan;
}

Matrix3d PlaneCovariance(const Vector3d& n) {
  return 4e-4 * n * n.transpose() + 1e-2 * (Matrix3d::Identity() - n * n.transpose());
}

// The scan's residuals as cost functions: one per point (chunk 0), or batches of `chunk`.
template <class Term>
std::vector<std::unique_ptr<ceres::CostFunction>> Shape(const std::vector<Term>& terms, int chunk) {
  if (chunk > 0) return MakeBatchFactors(terms, static_cast<size_t>(chunk));
  std::vector<std::unique_ptr<ceres::CostFunction>> out;
  for (const Term& t : terms) out.emplace_back(new PointFactor<Term>(t));
  return out;
}

std::vector<std::unique_ptr<ceres::CostFunction>> MakeFactors(Kind kind, int chunk) {
  const Scan& s = TheScan();
  std::vector<GicpTerm> gicp;
  std::vector<PointToPlaneTerm> p2p;
  std::vector<AngleTerm> angle;
  for (int i = 0; i < kPoints; ++i) {
    const Vector3d& n = s.normal_world[i];
    if (kind == Kind::kGicp) {
      gicp.push_back(GicpTerm::Create(s.p_body[i], PlaneCovariance(s.R.transpose() * n),
                                      s.p_world[i], PlaneCovariance(n), s.R));
    } else if (kind == Kind::kPointToPlane) {
      p2p.push_back(PointToPlaneTerm::Create(s.p_body[i], n, s.p_world[i]));
    } else {
      angle.emplace_back(AngleGeometry({s.R.transpose() * n, n}, s.R, AngleParams{}));
    }
  }
  if (kind == Kind::kGicp) return Shape(gicp, chunk);
  if (kind == Kind::kPointToPlane) return Shape(p2p, chunk);
  return Shape(angle, chunk);
}

std::vector<double> StartPose() {
  const Scan& s = TheScan();
  std::vector<double> pose(kPoseSize);
  SetPose(s.t + Vector3d(0.05, -0.04, 0.03),
          Eigen::Quaterniond(s.R * so3::Exp(Vector3d(0.01, 0.01, -0.02))), pose.data());
  return pose;
}

// Residuals and Jacobians of all kPoints points, called directly (no Ceres machinery).
void BM_Evaluate(benchmark::State& state, Kind kind) {
  const auto factors = MakeFactors(kind, static_cast<int>(state.range(0)));
  const std::vector<double> pose = StartPose();
  const double* params[] = {pose.data()};
  int rows = 0;
  for (const auto& f : factors) rows = std::max(rows, f->num_residuals());
  std::vector<double> r(rows), J(rows * kPoseSize);
  double* jacs[] = {J.data()};
  for (auto _ : state) {
    for (const auto& f : factors) f->Evaluate(params, r.data(), jacs);
    benchmark::DoNotOptimize(r.data());
    benchmark::DoNotOptimize(J.data());
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

// Builds the Ceres problem and runs 5 Levenberg-Marquardt iterations (tolerances off, so both
// shapes do the same work), as one outer iteration of the odometry would.
void BM_Solve(benchmark::State& state, Kind kind) {
  const auto factors = MakeFactors(kind, static_cast<int>(state.range(0)));
  PoseManifold manifold;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  options.max_num_iterations = 5;
  options.function_tolerance = 0.0;
  options.gradient_tolerance = 0.0;
  options.parameter_tolerance = 0.0;
  options.num_threads = 1;
  for (auto _ : state) {
    std::vector<double> pose = StartPose();
    ceres::Problem problem(problem_options);
    for (const auto& f : factors) problem.AddResidualBlock(f.get(), nullptr, pose.data());
    problem.SetManifold(pose.data(), &manifold);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    benchmark::DoNotOptimize(pose.data());
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
}

// Argument: points per residual block, 0 = one SizedCostFunction per point.
#define EALIO_FACTOR_SHAPES Arg(0)->Arg(64)->Arg(256)->Arg(1024)->Arg(kPoints)
BENCHMARK_CAPTURE(BM_Evaluate, gicp, Kind::kGicp)->EALIO_FACTOR_SHAPES;
BENCHMARK_CAPTURE(BM_Evaluate, point_to_plane, Kind::kPointToPlane)->EALIO_FACTOR_SHAPES;
BENCHMARK_CAPTURE(BM_Evaluate, angle, Kind::kAngle)->EALIO_FACTOR_SHAPES;
BENCHMARK_CAPTURE(BM_Solve, gicp, Kind::kGicp)->EALIO_FACTOR_SHAPES->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve, point_to_plane, Kind::kPointToPlane)
    ->EALIO_FACTOR_SHAPES->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve, angle, Kind::kAngle)
    ->EALIO_FACTOR_SHAPES->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ealio::factors
