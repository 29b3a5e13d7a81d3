#include "sim/surface_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

using Eigen::Vector3d;

constexpr double kMaxGridCells = 8e6;  // the grid's cell size doubles until it fits
constexpr int kLargeCells = 4096;      // a primitive over more cells is checked for every query

// The corner heights of ground cell (i, j), recovered from HeightAt at interior samples of its
// two triangles (split along the diagonal (i, j)-(i+1, j+1)). Each triangle is a plane, so
// three samples of the first give h00, h10, h11 and one of the second gives h01. False for a
// void cell.
bool CellCorners(const HeightField& ground, int i, int j, double h[4]) {
  const HeightFieldParams& g = ground.params();
  auto at = [&](double fu, double fv) {
    return ground.HeightAt(g.min.x() + (i + fu) * g.resolution,
                           g.min.y() + (j + fv) * g.resolution);
  };
  const double s1 = at(0.5, 0.25), s2 = at(0.75, 0.25), s3 = at(0.75, 0.5), s4 = at(0.25, 0.5);
  if (!std::isfinite(s1)) return false;
  const double b = (s2 - s1) / 0.25, c = (s3 - s2) / 0.25, a = s1 - 0.5 * b - 0.25 * c;
  h[0] = a;          // (i, j)
  h[1] = a + b;      // (i+1, j)
  h[3] = a + b + c;  // (i+1, j+1)
  // s4 = h00 + 0.5 (h01 - h00) + 0.25 (h11 - h01)
  h[2] = 4.0 * s4 - 2.0 * h[0] - h[3];  // (i, j+1)
  return true;
}

}  // namespace

double DistanceToSphere(const Vector3d& p, const Vector3d& center, double radius) {
  return std::abs((p - center).norm() - radius);
}

double DistanceToBox(const Vector3d& p, const Vector3d& center, const Vector3d& half,
                     double cos_yaw, double sin_yaw) {
  // Into the box frame (rotate by -yaw about z), then the box's signed distance.
  const Vector3d d = p - center;
  const Vector3d q(cos_yaw * d.x() + sin_yaw * d.y(), -sin_yaw * d.x() + cos_yaw * d.y(), d.z());
  const Vector3d e = q.cwiseAbs() - half;
  const double outside = e.cwiseMax(0.0).norm();
  const double inside = std::min(e.maxCoeff(), 0.0);
  return std::abs(outside + inside);
}

double DistanceToCylinder(const Vector3d& p, const Vector3d& base, const Vector3d& axis,
                          double radius, double length, bool capped) {
  // In the (radial, axial) half-plane the solid cylinder is the rectangle [0, r] x [0, L].
  const Vector3d d = p - base;
  const double s = d.dot(axis);
  const double rho = (d - s * axis).norm();
  const double dr = rho - radius;
  const double ds = std::abs(s - 0.5 * length) - 0.5 * length;  // > 0 beyond an end
  if (!capped) return std::hypot(dr, std::max(ds, 0.0));        // the tube and its rims
  const double outside = std::hypot(std::max(dr, 0.0), std::max(ds, 0.0));
  return std::abs(outside + std::min(std::max(dr, ds), 0.0));
}

// Closest point on a triangle by its Voronoi regions (Ericson, Real-Time Collision
// Detection, 5.1.5).
double DistanceToTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                          const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (ap - d1 / (d1 - d3) * ab).norm();
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (ap - d2 / (d2 - d6) * ac).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return (bp - (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (ap - ab * (vb * denom) - ac * (vc * denom)).norm();
}

double DistanceToPrimitive(const Vector3d& p, const Primitive& q) {
  switch (q.type) {
    case PrimitiveType::kBox:
      return DistanceToBox(p, q.a, q.b, q.cos_yaw, q.sin_yaw);
    case PrimitiveType::kCylinder:
      return DistanceToCylinder(p, q.a, q.b, q.radius, q.length, q.capped);
    case PrimitiveType::kSphere:
      return DistanceToSphere(p, q.a, q.radius);
  }
  return std::numeric_limits<double>::infinity();
}

SurfaceDistance::SurfaceDistance(const Scene& scene, const SurfaceDistanceParams& params)
    : scene_(scene), params_(params) {
  if (!(params.max_distance > 0.0) || !(params.cell_size > 0.0)) {
    throw SimError("SurfaceDistance: max_distance and cell_size must be positive");
  }
  BuildGrid();
}

void SurfaceDistance::BuildGrid() {
  const std::vector<Primitive>& prims = scene_.primitives();
  std::vector<Aabb> bounds;
  bounds.reserve(prims.size());
  Aabb all;
  for (const Primitive& p : prims) {
    bounds.push_back(BoundsOf(p));
    all.Extend(bounds.back());
  }
  if (prims.empty()) return;
  cell_ = params_.cell_size;
  origin_ = all.min;
  const Vector3d extent = all.max - all.min;
  auto cells = [&](double c) { return ((extent / c).array().floor() + 1.0).prod(); };
  while (cells(cell_) > kMaxGridCells) cell_ *= 2.0;
  nx_ = static_cast<int>(std::floor(extent.x() / cell_)) + 1;
  ny_ = static_cast<int>(std::floor(extent.y() / cell_)) + 1;
  nz_ = static_cast<int>(std::floor(extent.z() / cell_)) + 1;
  const size_t n = static_cast<size_t>(nx_) * ny_ * nz_;
  // Two passes over the primitives' cell ranges: count, then fill (compressed rows).
  std::vector<std::uint32_t> count(n + 1, 0);
  auto for_cells = [&](const Aabb& b, auto f) {
    const GridIndex lo = CellOf(b.min), hi = CellOf(b.max);
    for (int k = lo.z; k <= hi.z; ++k)
      for (int j = lo.y; j <= hi.y; ++j)
        for (int i = lo.x; i <= hi.x; ++i) f((static_cast<size_t>(k) * ny_ + j) * nx_ + i);
  };
  auto span = [&](const Aabb& b) {
    const GridIndex lo = CellOf(b.min), hi = CellOf(b.max);
    return static_cast<double>(hi.x - lo.x + 1) * (hi.y - lo.y + 1) * (hi.z - lo.z + 1);
  };
  for (std::uint32_t idx = 0; idx < bounds.size(); ++idx) {
    if (span(bounds[idx]) > kLargeCells) {
      large_.push_back(idx);
    } else {
      for_cells(bounds[idx], [&](size_t c) { ++count[c + 1]; });
    }
  }
  for (size_t c = 0; c < n; ++c) count[c + 1] += count[c];
  cell_begin_ = count;
  cell_items_.resize(count[n]);
  for (std::uint32_t idx = 0; idx < bounds.size(); ++idx) {
    if (span(bounds[idx]) > kLargeCells) continue;
    for_cells(bounds[idx], [&](size_t c) { cell_items_[count[c]++] = idx; });
  }
}

SurfaceDistance::GridIndex SurfaceDistance::CellOf(const Vector3d& p) const {
  auto index = [&](double v, double o, int n) {
    return std::clamp(static_cast<int>(std::floor((v - o) / cell_)), 0, n - 1);
  };
  return {index(p.x(), origin_.x(), nx_), index(p.y(), origin_.y(), ny_),
          index(p.z(), origin_.z(), nz_)};
}

void SurfaceDistance::VisitCell(const Vector3d& p, int i, int j, int k, double* best) const {
  const size_t c = (static_cast<size_t>(k) * ny_ + j) * nx_ + i;
  const std::vector<Primitive>& prims = scene_.primitives();
  for (std::uint32_t e = cell_begin_[c]; e < cell_begin_[c + 1]; ++e) {
    *best = std::min(*best, DistanceToPrimitive(p, prims[cell_items_[e]]));
  }
}

void SurfaceDistance::VisitShell(const Vector3d& p, const GridIndex& c, int r, double* best) const {
  const int i0 = std::max(c.x - r, 0), i1 = std::min(c.x + r, nx_ - 1);
  const int j0 = std::max(c.y - r, 0), j1 = std::min(c.y + r, ny_ - 1);
  const int k0 = std::max(c.z - r, 0), k1 = std::min(c.z + r, nz_ - 1);
  for (int i = i0; i <= i1; ++i) {
    for (int j = j0; j <= j1; ++j) {
      const bool side = std::abs(i - c.x) == r || std::abs(j - c.y) == r;
      if (side) {
        for (int k = k0; k <= k1; ++k) VisitCell(p, i, j, k, best);
      } else {  // inside the shell's xy square (r > 0) only its top and bottom are new
        for (const int k : {c.z - r, c.z + r}) {
          if (k >= 0 && k < nz_) VisitCell(p, i, j, k, best);
        }
      }
    }
  }
}

void SurfaceDistance::PrimitiveDistance(const Vector3d& p, double* best) const {
  const std::vector<Primitive>& prims = scene_.primitives();
  for (std::uint32_t idx : large_) *best = std::min(*best, DistanceToPrimitive(p, prims[idx]));
  if (nx_ == 0) return;
  // The query's cell index unclamped: a point outside the grid starts its shells outside.
  const Vector3d u = (p - origin_) / cell_;
  const GridIndex c{static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y())),
                    static_cast<int>(std::floor(u.z()))};
  // Distance from p to the grid's box: shells nearer than that are empty.
  const Vector3d grid_max = origin_ + cell_ * Vector3d(nx_, ny_, nz_);
  const double to_grid = (origin_ - p).cwiseMax(p - grid_max).cwiseMax(0.0).norm();
  if (to_grid >= *best) return;
  for (int r = 0;; ++r) {
    // Every cell of shell r is at least (r - 1) cells away along some axis.
    if (r >= 1 && (r - 1) * cell_ >= *best) break;
    const bool overlaps = c.x + r >= 0 && c.x - r < nx_ && c.y + r >= 0 && c.y - r < ny_ &&
                          c.z + r >= 0 && c.z - r < nz_;
    if (overlaps) VisitShell(p, c, r, best);
  }
}

void SurfaceDistance::GroundDistance(const Vector3d& p, double* best) const {
  const HeightField& ground = scene_.ground();
  if (ground.empty()) return;
  const HeightFieldParams& g = ground.params();
  const double res = g.resolution;
  const double reach = *best;
  const int nx = static_cast<int>(std::ceil((g.max.x() - g.min.x()) / res));
  const int ny = static_cast<int>(std::ceil((g.max.y() - g.min.y()) / res));
  const int i0 = std::max(static_cast<int>(std::floor((p.x() - reach - g.min.x()) / res)), 0);
  const int i1 = std::min(static_cast<int>(std::floor((p.x() + reach - g.min.x()) / res)), nx - 1);
  const int j0 = std::max(static_cast<int>(std::floor((p.y() - reach - g.min.y()) / res)), 0);
  const int j1 = std::min(static_cast<int>(std::floor((p.y() + reach - g.min.y()) / res)), ny - 1);
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const double x0 = g.min.x() + i * res, y0 = g.min.y() + j * res;
      const double dx = std::max({x0 - p.x(), p.x() - x0 - res, 0.0});
      const double dy = std::max({y0 - p.y(), p.y() - y0 - res, 0.0});
      if (dx * dx + dy * dy >= *best * *best) continue;
      double h[4];
      if (!CellCorners(ground, i, j, h)) continue;
      const Vector3d p00(x0, y0, h[0]), p10(x0 + res, y0, h[1]), p01(x0, y0 + res, h[2]),
          p11(x0 + res, y0 + res, h[3]);
      *best = std::min(
          {*best, DistanceToTriangle(p, p00, p10, p11), DistanceToTriangle(p, p00, p11, p01)});
    }
  }
}

double SurfaceDistance::Distance(const Vector3d& p) const {
  double best = params_.max_distance;
  // The vertical gap to the mesh is the distance to one of its points: a first bound that
  // keeps the searches below small for the common case of a point on or near the ground.
  const double h = scene_.ground().HeightAt(p.x(), p.y());
  if (std::isfinite(h)) best = std::min(best, std::abs(p.z() - h));
  PrimitiveDistance(p, &best);
  GroundDistance(p, &best);
  return best;
}

std::vector<double> SurfaceDistance::Distances(const std::vector<Vector3d>& points) const {
  std::vector<double> out;
  out.reserve(points.size());
  for (const Vector3d& p : points) out.push_back(Distance(p));
  return out;
}

}  // namespace ealio::sim
