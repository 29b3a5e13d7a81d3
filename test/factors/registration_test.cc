// One-scan registration: a synthetic scan of a room with boxes, misaligned by a known pose, is
// registered back with the LiDAR residuals (Ceres, no IMU). Correspondences come from the known
// surface membership of each point (nearest map point on the same surface for GICP; the map's
// fitted plane for point-to-plane and angle), recomputed at every outer iteration.
#include <cmath>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "factor_test_utils.h"
#include "factors/angle_factor.h"
#include "factors/gicp_factor.h"
#include "factors/point_to_plane_factor.h"
#include "factors/pose_manifold.h"

namespace ealio::factors {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct Face {
  Vector3d center, u, v;  // the rectangle center + a u + b v, |a| <= 1, |b| <= 1
  double Area() const { return 4.0 * u.norm() * v.norm(); }
};

// A 10 x 8 x 3 m room, an axis-aligned box and a box yawed by 30 degrees.
std::vector<Face> RoomScene() {
  std::vector<Face> faces;
  auto box = [&](const Vector3d& c, const Vector3d& half, double yaw, bool closed) {
    const Matrix3d R = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
    const Vector3d ex = R.col(0) * half.x(), ey = R.col(1) * half.y(), ez = R.col(2) * half.z();
    faces.push_back({c + ez, ex, ey});
    faces.push_back({c + ex, ey, ez});
    faces.push_back({c - ex, ey, ez});
    faces.push_back({c + ey, ex, ez});
    faces.push_back({c - ey, ex, ez});
    if (closed) faces.push_back({c - ez, ex, ey});
  };
  box(Vector3d(0, 0, 1.5), Vector3d(5, 4, 1.5), 0.0, true);  // the room itself
  box(Vector3d(2, 1.5, 0.5), Vector3d(0.5, 0.5, 0.5), 0.0, false);
  box(Vector3d(-2, -1.5, 0.75), Vector3d(0.6, 0.4, 0.75), M_PI / 6.0, false);
  return faces;
}

struct Cloud {
  std::vector<Vector3d> points;
  std::vector<int> face;
};

// Points sampled uniformly over the faces (about `density` a square metre), 2 cm noise.
Cloud Sample(const std::vector<Face>& faces, double density, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  Cloud cloud;
  for (size_t f = 0; f < faces.size(); ++f) {
    const int n = static_cast<int>(faces[f].Area() * density) + 20;
    for (int i = 0; i < n; ++i) {
      cloud.points.push_back(faces[f].center + u(*rng) * faces[f].u + u(*rng) * faces[f].v +
                             Vector3d(noise(*rng), noise(*rng), noise(*rng)));
      cloud.face.push_back(static_cast<int>(f));
    }
  }
  return cloud;
}

struct Plane {
  Vector3d centroid, normal;
};

// The plane fitted to each face's points (smallest principal direction).
std::vector<Plane> FitPlanes(const Cloud& cloud, int num_faces) {
  std::vector<Plane> planes(num_faces);
  for (int f = 0; f < num_faces; ++f) {
    Vector3d mean = Vector3d::Zero();
    int n = 0;
    for (size_t i = 0; i < cloud.points.size(); ++i) {
      if (cloud.face[i] == f) mean += cloud.points[i], ++n;
    }
    mean /= n;
    Matrix3d cov = Matrix3d::Zero();
    for (size_t i = 0; i < cloud.points.size(); ++i) {
      if (cloud.face[i] == f)
        cov += (cloud.points[i] - mean) * (cloud.points[i] - mean).transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(cov);
    planes[f] = {mean, eig.eigenvectors().col(0)};
  }
  return planes;
}

// The covariance of points on a plane: sigma_n along the normal, sigma_t within the plane.
Matrix3d PlaneCovariance(const Vector3d& n) {
  const double sigma_n = 0.02, sigma_t = 0.1;
  return sigma_n * sigma_n * n * n.transpose() +
         sigma_t * sigma_t * (Matrix3d::Identity() - n * n.transpose());
}

struct Mode {
  bool gicp, p2p, angle;
  AngleResidualType angle_type;
  bool batched;
  std::string name;
  double max_angle_deg = 0.1;
};

// gtest prints the case by its name instead of its bytes.
void PrintTo(const Mode& c, std::ostream* os) { *os << c.name; }

class RegistrationTest : public ::testing::TestWithParam<Mode> {
 protected:
  void SetUp() override {
    std::mt19937 rng(2024);
    faces_ = RoomScene();
    map_ = Sample(faces_, 60.0, &rng);
    map_planes_ = FitPlanes(map_, static_cast<int>(faces_.size()));
    R_true_ = so3::Exp(Vector3d(0.1, -0.05, 0.6));
    t_true_ = Vector3d(0.5, -0.3, 1.2);
    scan_ = Sample(faces_, 15.0, &rng);
    for (Vector3d& p : scan_.points) p = R_true_.transpose() * (p - t_true_);  // to the body
    scan_planes_ = FitPlanes(scan_, static_cast<int>(faces_.size()));
  }

  Vector3d NearestOnFace(const Vector3d& p_world, int face) const {
    double best = 1e300;
    Vector3d nearest = Vector3d::Zero();
    for (size_t i = 0; i < map_.points.size(); ++i) {
      if (map_.face[i] != face) continue;
      const double d = (map_.points[i] - p_world).squaredNorm();
      if (d < best) best = d, nearest = map_.points[i];
    }
    return nearest;
  }

  // Builds this scan's residual blocks at the current estimate into `problem`.
  void AddResiduals(const Mode& mode, const Matrix3d& R, const Vector3d& t, double* pose,
                    ceres::Problem* problem) const {
    std::vector<GicpTerm> gicp;
    std::vector<PointToPlaneTerm> p2p;
    std::vector<AngleObservation> angle;
    for (size_t i = 0; i < scan_.points.size(); ++i) {
      const Vector3d& p = scan_.points[i];
      const int f = scan_.face[i];
      const Plane& plane = map_planes_[f];
      if (mode.gicp) {
        gicp.push_back(GicpTerm::Create(p, PlaneCovariance(scan_planes_[f].normal),
                                        NearestOnFace(R * p + t, f), PlaneCovariance(plane.normal),
                                        R));
      }
      if (mode.p2p) p2p.push_back(PointToPlaneTerm::Create(p, plane.normal, plane.centroid, 50.0));
      if (mode.angle) angle.push_back({scan_planes_[f].normal, plane.normal});
    }
    AngleParams angle_params;
    angle_params.type = mode.angle_type;
    angle_params.weight = 10.0;
    if (mode.batched) {
      if (mode.gicp) problem->AddResidualBlock(new GicpBatchFactor(gicp), nullptr, pose);
      if (mode.p2p) problem->AddResidualBlock(new PointToPlaneBatchFactor(p2p), nullptr, pose);
      if (mode.angle) {
        problem->AddResidualBlock(CreateAngleBatchFactor(angle, R, angle_params), nullptr, pose);
      }
      return;
    }
    for (const GicpTerm& term : gicp)
      problem->AddResidualBlock(new GicpFactor(term), nullptr, pose);
    for (const PointToPlaneTerm& term : p2p) {
      problem->AddResidualBlock(new PointToPlaneFactor(term), nullptr, pose);
    }
    for (const AngleObservation& obs : angle) {
      problem->AddResidualBlock(CreateAngleFactor(obs, R, angle_params), nullptr, pose);
    }
  }

  std::vector<Face> faces_;
  Cloud map_, scan_;
  std::vector<Plane> map_planes_, scan_planes_;
  Matrix3d R_true_;
  Vector3d t_true_;
};

TEST_P(RegistrationTest, RecoversAKnownMisalignment) {
  const Mode mode = GetParam();
  double pose[7];
  SetPose(t_true_ + Vector3d(0.15, -0.1, 0.08),
          Eigen::Quaterniond(R_true_ * so3::Exp(Vector3d(0.02, -0.025, 0.03))), pose);
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  PoseManifold manifold;
  ceres::Solver::Options options;
  options.max_num_iterations = 50;
  options.linear_solver_type = ceres::DENSE_QR;
  for (int outer = 0; outer < 5; ++outer) {
    ceres::Problem problem(problem_options);
    AddResiduals(mode, PoseRotation(pose).toRotationMatrix(), PosePosition(pose), pose, &problem);
    problem.SetManifold(pose, &manifold);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  }
  const double angle_deg =
      so3::Log(R_true_.transpose() * PoseRotation(pose).toRotationMatrix()).norm() * 180.0 / M_PI;
  const double translation_m = (PosePosition(pose) - t_true_).norm();
  RecordProperty("rotation_error_deg", std::to_string(angle_deg));
  RecordProperty("translation_error_m", std::to_string(translation_m));
  EXPECT_LT(angle_deg, mode.max_angle_deg);
  if (mode.gicp || mode.p2p) {  // the angle residual alone does not see translation
    EXPECT_LT(translation_m, 0.01);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Modes, RegistrationTest,
    ::testing::Values(
        Mode{true, false, false, AngleResidualType::kPaperDot, false, "Gicp"},
        Mode{true, false, false, AngleResidualType::kPaperDot, true, "GicpBatch"},
        Mode{false, true, false, AngleResidualType::kPaperDot, false, "PointToPlane"},
        Mode{false, true, false, AngleResidualType::kPaperDot, true, "PointToPlaneBatch"},
        // The paper's residual alone: 1 - cos is quartic in the angle near the optimum, so its
        // minimiser is dominated by the worst normals (the small box faces, ~35 points each,
        // whose fitted normals are off by ~0.7 deg) and lands ~0.2 deg off; the cross variant,
        // quadratic in the angle, averages them like least squares does.
        Mode{false, false, true, AngleResidualType::kPaperDot, true, "AngleDotOnlyBatch", 0.3},
        Mode{false, false, true, AngleResidualType::kCross, true, "AngleCrossOnlyBatch"},
        Mode{false, true, true, AngleResidualType::kPaperDot, false, "PointToPlaneAngle"},
        Mode{true, true, true, AngleResidualType::kPaperDot, false, "AllDot"},
        Mode{true, true, true, AngleResidualType::kPaperDot, true, "AllDotBatch"},
        Mode{true, true, true, AngleResidualType::kCross, true, "AllCrossBatch"}),
    [](const ::testing::TestParamInfo<Mode>& info) { return info.param.name; });

}  // namespace
}  // namespace ealio::factors
