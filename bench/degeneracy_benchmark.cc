// The cost of the degeneracy assessment of one scan (paper Sec. III-C): extracting H from the
// solved problem (direct accumulation vs ceres::Problem::Evaluate), reading e_theta, and the
// block decompositions and scores. 5,000 LiDAR residuals, per-point or batched residual blocks,
// with and without a robust loss.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include "core/pose.h"
#include "core/so3.h"
#include "degeneracy/degeneracy_score.h"
#include "factors/angle_factor.h"
#include "factors/lidar_hessian.h"
#include "factors/point_to_plane_factor.h"
#include "factors/pose_manifold.h"

namespace ealio {
namespace {

constexpr int kResiduals = 5000;

// 5,000 random plane observations around a pose; half point-to-plane, half angle when `mixed`.
struct Window {
  Window(bool batched, bool mixed, bool with_loss) {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> n(0.0, 1.0);
    const Eigen::Matrix3d R = so3::Exp(Eigen::Vector3d(0.1, -0.2, 0.3));
    SetPose(Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond(R), pose);
    problem.AddParameterBlock(pose, kPoseSize, new factors::PoseManifold());
    const int num_angle = mixed ? kResiduals / 2 : 0;
    std::vector<factors::PointToPlaneTerm> planes;
    std::vector<factors::AngleObservation> angles;
    for (int i = 0; i < kResiduals; ++i) {
      const Eigen::Vector3d p_body(10 * n(rng), 10 * n(rng), 2 * n(rng));
      const Eigen::Vector3d normal = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      if (i < num_angle) {
        factors::AngleObservation obs;
        obs.direction_body = R.transpose() * normal + 0.05 * Eigen::Vector3d(n(rng), n(rng), 0);
        obs.normal_map = normal;
        angles.push_back(obs);
      } else {
        const Eigen::Vector3d p_world = R * p_body + Eigen::Vector3d(1, 2, 3);
        planes.push_back(
            factors::PointToPlaneTerm::Create(p_body, normal, p_world + 0.02 * n(rng) * normal));
      }
    }
    const auto loss = [with_loss]() -> ceres::LossFunction* {
      return with_loss ? new ceres::CauchyLoss(0.01) : nullptr;
    };
    if (batched) {
      blocks.point_to_plane.push_back(
          problem.AddResidualBlock(new factors::PointToPlaneBatchFactor(planes), loss(), pose));
      if (!angles.empty()) {
        blocks.angle.push_back(
            problem.AddResidualBlock(factors::CreateAngleBatchFactor(angles, R), loss(), pose));
      }
    } else {
      for (const auto& t : planes) {
        blocks.point_to_plane.push_back(
            problem.AddResidualBlock(new factors::PointToPlaneFactor(t), loss(), pose));
      }
      for (const auto& obs : angles) {
        blocks.angle.push_back(
            problem.AddResidualBlock(factors::CreateAngleFactor(obs, R), loss(), pose));
      }
    }
  }
  ceres::Problem problem;
  double pose[kPoseSize];
  factors::LidarResidualBlocks blocks;
};

// Args: batched (0/1), robust loss (0/1).
void BM_HessianDirect(benchmark::State& state) {
  Window w(state.range(0) != 0, false, state.range(1) != 0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        factors::HessianByDirectEvaluation(w.problem, w.pose, w.blocks.point_to_plane, true));
  }
  state.SetItemsProcessed(state.iterations() * kResiduals);
}
BENCHMARK(BM_HessianDirect)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMicrosecond);

void BM_HessianProblemEvaluate(benchmark::State& state) {
  Window w(state.range(0) != 0, false, state.range(1) != 0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        factors::HessianByProblemEvaluate(w.problem, w.pose, w.blocks.point_to_plane, true));
  }
  state.SetItemsProcessed(state.iterations() * kResiduals);
}
BENCHMARK(BM_HessianProblemEvaluate)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMicrosecond);

// The pipeline's call with the defaults: 2,500 point-to-plane + 2,500 angle residuals, H and
// e_theta; arg: batched.
void BM_ComputeLidarHessian(benchmark::State& state) {
  Window w(state.range(0) != 0, true, false);
  for (auto _ : state) {
    benchmark::DoNotOptimize(factors::ComputeLidarHessian(w.problem, w.pose, w.blocks));
  }
}
BENCHMARK(BM_ComputeLidarHessian)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Eqs. (10)-(15) on a 6x6 H: two 3x3 eigen-decompositions and the scores.
void BM_AssessDegeneracy(benchmark::State& state) {
  Window w(true, false, false);
  const Eigen::Matrix<double, 6, 6> H =
      factors::HessianByDirectEvaluation(w.problem, w.pose, w.blocks.point_to_plane, false);
  for (auto _ : state) {
    benchmark::DoNotOptimize(degeneracy::AssessDegeneracy(H, 0.01));
  }
}
BENCHMARK(BM_AssessDegeneracy);

}  // namespace
}  // namespace ealio
