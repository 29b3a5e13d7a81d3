#include "mapping/correspondence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mapping/covariance.h"
#include "mapping/direction_code.h"
#include "mapping/mapping_error.h"

namespace ealio::mapping {
namespace {

// The noise-corrected scatter must still span a plane: its second eigenvalue at least this many
// times the magnitude of its smallest. Below, what the correction leaves is the sampling noise of
// a handful of points, not a surface.
constexpr double kResolvedPlaneRatio = 2.0;

// The 7 voxels of the GICP search: own, then the 6 face neighbours.
constexpr int kNearby7[7][3] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0},
                                {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};

// The 27 voxels of the k-NN search, nearest first (own, faces, edges, corners), so that the
// k-th best distance shrinks early and prunes the farther voxels.
struct Offsets27 {
  std::array<std::array<int, 3>, 27> d;
  Offsets27() {
    int n = 0;
    for (int ring = 0; ring <= 3; ++ring) {
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            if (std::abs(dx) + std::abs(dy) + std::abs(dz) == ring) d[n++] = {dx, dy, dz};
          }
        }
      }
    }
  }
};
const Offsets27 kNearby27;

// The squared distances from p, along each axis, to the slabs of the three layers of voxels
// around its own (offsets -1, 0, +1): the distance to a neighbour voxel's box is the sum of
// its three slab terms, 9 evaluations for the 27 boxes instead of 81.
std::array<std::array<double, 3>, 3> SlabDistances(const Eigen::Vector3d& p, const VoxelKey& key,
                                                   double size) {
  const int own[3] = {key.x, key.y, key.z};
  std::array<std::array<double, 3>, 3> dd;
  for (int i = 0; i < 3; ++i) {
    for (int o = -1; o <= 1; ++o) {
      const double lo = (own[i] + o) * size;
      const double d = std::max({lo - p(i), p(i) - (lo + size), 0.0});
      dd[i][o + 1] = d * d;
    }
  }
  return dd;
}

// Orients n so that its largest-magnitude component is positive (a deterministic choice
// when no viewpoint is known).
Eigen::Vector3d Canonical(const Eigen::Vector3d& n) {
  Eigen::Index i;
  n.cwiseAbs().maxCoeff(&i);
  return n(i) < 0.0 ? Eigen::Vector3d(-n) : n;
}

}  // namespace

CorrespondenceSearch::CorrespondenceSearch(const VoxelMap& map, const CorrespondenceParams& params)
    : map_(map), params_(params) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw MappingError("CorrespondenceParams: " + what);
  };
  require(params_.plane_k > 2 && params_.plane_k <= kMaxPlaneNeighbors,
          "plane_k must be in [3, " + std::to_string(kMaxPlaneNeighbors) + "], got " +
              std::to_string(params_.plane_k));
  require(std::isfinite(params_.plane_radius) && params_.plane_radius > 0.0 &&
              params_.plane_radius <= map.params().voxel_size,
          "plane_radius must be in (0, voxel_size], got " + std::to_string(params_.plane_radius));
  require(std::isfinite(params_.plane_max_residual) && params_.plane_max_residual > 0.0,
          "plane_max_residual must be positive");
  require(std::isfinite(params_.range_sigma) && params_.range_sigma >= 0.0,
          "range_sigma must be finite and >= 0");
  require(std::isfinite(params_.plane_max_voxel_angle_deg) &&
              params_.plane_max_voxel_angle_deg >= 0.0 && params_.plane_max_voxel_angle_deg < 90.0,
          "plane_max_voxel_angle_deg must be in [0, 90)");
  cos_max_voxel_angle_ = std::cos(params_.plane_max_voxel_angle_deg * M_PI / 180.0);
}

bool CorrespondenceSearch::FindGicpTarget(const Eigen::Vector3d& p_world, GicpTarget* out) const {
  *out = GicpTarget();
  VoxelKey key;
  if (!map_.KeyOfPoint(p_world, &key)) return false;
  const Voxel* best = nullptr;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const auto& d : kNearby7) {
    const Voxel* v = map_.Find(key.Offset(d[0], d[1], d[2]));
    if (v == nullptr || !v->has_covariance) continue;
    if (params_.gicp_rule == GicpTargetRule::kFirstValid) {
      best = v;
      break;
    }
    const double d2 = (v->mean - p_world).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = v;
    }
  }
  if (best == nullptr) return false;
  out->valid = true;
  out->mean = best->mean;
  out->covariance = best->regularized_covariance;
  out->confidence = best->confidence;
  out->voxel = best;
  return true;
}

int CorrespondenceSearch::FindNearest(
    const Eigen::Vector3d& p_world, int k, double radius,
    std::array<Eigen::Vector3d, kMaxPlaneNeighbors>* points,
    std::array<double, kMaxPlaneNeighbors>* d2s,
    std::array<std::uint32_t, kMaxPlaneNeighbors>* beam_codes) const {
  const double size = map_.params().voxel_size;
  if (k < 1 || k > kMaxPlaneNeighbors || !(radius > 0.0) || radius > size) {
    throw MappingError(
        "CorrespondenceSearch::FindNearest: k must be in [1, 16] and radius in "
        "(0, voxel_size]");
  }
  VoxelKey key;
  if (!map_.KeyOfPoint(p_world, &key)) return 0;
  const auto dd = SlabDistances(p_world, key, size);
  const auto box_d2 = [&dd](const std::array<int, 3>& d) {
    return dd[0][d[0] + 1] + dd[1][d[1] + 1] + dd[2][d[2] + 1];
  };
  int found = 0;
  double worst = radius * radius;  // the k-th best once k are found, else the radius
  // The buckets of every voxel within the radius are requested first, so that their cache
  // misses overlap; the search then skips those the shrinking k-th distance rules out.
  for (const auto& d : kNearby27.d) {
    if (box_d2(d) <= worst) map_.PrefetchBucket(key.Offset(d[0], d[1], d[2]));
  }
  for (const auto& d : kNearby27.d) {
    if (box_d2(d) > worst) continue;
    const VoxelKey nk = key.Offset(d[0], d[1], d[2]);
    const VoxelMap::Points v = map_.FindPoints(nk);
    if (v.count == 0) continue;
    // Distances from the stored offsets, relative to the voxel's centre: most points are
    // rejected, and only the kept ones are turned into world points.
    const Eigen::Vector3d center = VoxelCenter(nk, size);
    const Eigen::Vector3d rel = p_world - center;
    for (int i = 0; i < v.count; ++i) {
      const double d2 = (v.offsets[i].cast<double>() - rel).squaredNorm();
      if (d2 > worst || (found == k && d2 == worst)) continue;
      const Eigen::Vector3d q = center + v.offsets[i].cast<double>();
      // Insertion into the sorted arrays (ties keep the earlier point: deterministic).
      int j = std::min(found, k - 1);
      while (j > 0 && (*d2s)[j - 1] > d2) {
        (*d2s)[j] = (*d2s)[j - 1];
        (*points)[j] = (*points)[j - 1];
        if (beam_codes != nullptr) (*beam_codes)[j] = (*beam_codes)[j - 1];
        --j;
      }
      (*d2s)[j] = d2;
      (*points)[j] = q;
      if (beam_codes != nullptr) (*beam_codes)[j] = v.beams ? v.beams[i] : kUnknownDirection;
      if (found < k) ++found;
      if (found == k) worst = (*d2s)[k - 1];
    }
  }
  return found;
}

bool CorrespondenceSearch::FitPlane(const Eigen::Vector3d& p_world, PlaneTarget* out) const {
  *out = PlaneTarget();
  std::array<Eigen::Vector3d, kMaxPlaneNeighbors> pts;
  std::array<double, kMaxPlaneNeighbors> d2s;
  std::array<std::uint32_t, kMaxPlaneNeighbors> codes;
  const int k = params_.plane_k;
  const bool correct = params_.range_sigma > 0.0;
  out->num_points =
      FindNearest(p_world, k, params_.plane_radius, &pts, &d2s, correct ? &codes : nullptr);
  if (out->num_points < k) return false;
  MomentSums sums(pts[0]);
  for (int i = 0; i < k; ++i) sums.Add(pts[i]);
  const Eigen::Matrix3d covariance = sums.Covariance();
  const SurfaceShape shape = AnalyzeCovariance(covariance, /*fast=*/true);
  out->normal = shape.normal;
  Beams beams;
  if (correct && DecodeBeams(codes, k, &beams)) {
    if (const auto n = NoiseCorrectedNormal(beams, k, covariance)) out->normal = *n;
    out->normal_noise = NormalNoise(beams, k, shape, out->normal);
  }
  out->centroid = sums.Mean();
  out->offset = -out->normal.dot(out->centroid);
  out->nearest = pts[0];
  out->planarity = shape.planarity;
  for (int i = 0; i < k; ++i) {
    out->max_residual = std::max(out->max_residual, std::abs(out->SignedDistance(pts[i])));
  }
  // Collinear neighbours (l_mid ~ 0) pass the residual test for any plane through their
  // line, so they are rejected as well.
  const double tiny = 1e-12 * std::max(shape.eigenvalues(2), 1e-300);
  out->valid = out->max_residual <= params_.plane_max_residual && shape.eigenvalues(1) > tiny &&
               AgreesWithVoxel(*out);
  return out->valid;
}

bool CorrespondenceSearch::DecodeBeams(const std::array<std::uint32_t, kMaxPlaneNeighbors>& codes,
                                       int k, Beams* beams) {
  for (int i = 0; i < k; ++i) {
    if (!DecodeDirection(codes[i], &(*beams)[i])) return false;
  }
  return true;
}

Eigen::Matrix3d CorrespondenceSearch::NormalNoise(const Beams& beams, int k,
                                                  const SurfaceShape& shape,
                                                  const Eigen::Vector3d& normal) const {
  // A total-least-squares normal moves along an in-plane axis e_j by sum_i (x_i . e_j) e_i /
  // (k lambda_j) for noise e_i along it at the k points x_i (about their mean): variance
  // sigma_n^2 / (k lambda_j). The noise along the normal is the range noise's share along it.
  double along_normal = 0.0;
  for (int i = 0; i < k; ++i) along_normal += beams[i].dot(normal) * beams[i].dot(normal);
  const double sigma_n2 = params_.range_sigma * params_.range_sigma * along_normal / k;
  Eigen::Matrix3d noise = Eigen::Matrix3d::Zero();
  for (int j = 1; j <= 2; ++j) {
    if (!(shape.eigenvalues(j) > 0.0)) return Eigen::Matrix3d::Zero();
    const Eigen::Vector3d e = shape.eigenvectors.col(j);
    noise += sigma_n2 / (k * shape.eigenvalues(j)) * e * e.transpose();
  }
  return noise;
}

std::optional<Eigen::Vector3d> CorrespondenceSearch::NoiseCorrectedNormal(
    const Beams& beams, int k, const Eigen::Matrix3d& covariance) const {
  // Independent noise e_i along the unit beams u_i adds, in expectation, (k - 1) / k^2 *
  // sigma^2 * sum u_i u_i^T to the scatter about the mean (the covariance divided by k).
  Eigen::Matrix3d noise = Eigen::Matrix3d::Zero();
  for (int i = 0; i < k; ++i) noise += beams[i] * beams[i].transpose();
  const double sigma2 = params_.range_sigma * params_.range_sigma;
  const double scale = sigma2 * (k - 1) / (static_cast<double>(k) * k);
  const SurfaceShape shape = AnalyzeCovariance(covariance - scale * noise, /*fast=*/true);
  if (!(shape.eigenvalues(1) > kResolvedPlaneRatio * std::abs(shape.eigenvalues(0)))) {
    return std::nullopt;
  }
  return shape.normal;
}

bool CorrespondenceSearch::AgreesWithVoxel(const PlaneTarget& plane) const {
  if (params_.plane_max_voxel_angle_deg <= 0.0) return true;
  const Voxel* v = map_.FindPoint(plane.nearest);
  if (v == nullptr || !v->has_covariance) return false;
  return std::abs(v->normal.dot(plane.normal)) >= cos_max_voxel_angle_;
}

bool CorrespondenceSearch::FindPlane(const Eigen::Vector3d& p_world,
                                     const Eigen::Vector3d& viewpoint_world,
                                     PlaneTarget* out) const {
  if (!FitPlane(p_world, out)) return false;
  if (out->normal.dot(viewpoint_world - out->centroid) < 0.0) {
    out->normal = -out->normal;
    out->offset = -out->offset;
  }
  return true;
}

bool CorrespondenceSearch::FindPlane(const Eigen::Vector3d& p_world, PlaneTarget* out) const {
  if (!FitPlane(p_world, out)) return false;
  const Eigen::Vector3d n = Canonical(out->normal);
  if (n.dot(out->normal) < 0.0) {
    out->normal = n;
    out->offset = -out->offset;
  }
  return true;
}

}  // namespace ealio::mapping
