#include "sim/height_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sim/random.h"
#include "sim/sim_error.h"

namespace ealio::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Visits the cells of a regular 2-D grid that the ray's xy projection crosses over
// [t0, t1], in order (Amanatides & Woo). `visit(i, j, t_enter, t_exit)` returns true to stop.
template <typename Visit>
void MarchGrid(const Ray& ray, const Eigen::Vector2d& origin, double cell, int nx, int ny,
               double t0, double t1, Visit visit) {
  const double x = ray.origin.x() + t0 * ray.dir.x() - origin.x();
  const double y = ray.origin.y() + t0 * ray.dir.y() - origin.y();
  int i = std::clamp(static_cast<int>(std::floor(x / cell)), 0, nx - 1);
  int j = std::clamp(static_cast<int>(std::floor(y / cell)), 0, ny - 1);
  const int si = ray.dir.x() > 0.0 ? 1 : -1;
  const int sj = ray.dir.y() > 0.0 ? 1 : -1;
  const double ax = std::abs(ray.dir.x()), ay = std::abs(ray.dir.y());
  const double dtx = ax > 1e-15 ? cell / ax : kInf;
  const double dty = ay > 1e-15 ? cell / ay : kInf;
  // Parameter of the next vertical / horizontal grid line.
  double tx = ax > 1e-15 ? t0 + ((si > 0 ? (i + 1) * cell - x : x - i * cell) / ax) : kInf;
  double ty = ay > 1e-15 ? t0 + ((sj > 0 ? (j + 1) * cell - y : y - j * cell) / ay) : kInf;
  double t = t0;
  while (t < t1) {
    const double t_exit = std::min({tx, ty, t1});
    if (visit(i, j, t, t_exit)) return;
    t = t_exit;
    if (tx < ty) {
      i += si, tx += dtx;
    } else {
      j += sj, ty += dty;
    }
    if (i < 0 || j < 0 || i >= nx || j >= ny) return;
  }
}

// True if the ray's height over [t0, t1] overlaps [lo, hi].
bool HeightOverlaps(const Ray& ray, double t0, double t1, double lo, double hi) {
  const double z0 = ray.origin.z() + t0 * ray.dir.z();
  const double z1 = ray.origin.z() + t1 * ray.dir.z();
  return std::max(z0, z1) >= lo && std::min(z0, z1) <= hi;
}

}  // namespace

bool GroundRegion::Contains(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d d = xy - center;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double u = c * d.x() + s * d.y();
  const double v = -s * d.x() + c * d.y();
  return std::abs(u) <= 0.5 * size.x() && std::abs(v) <= 0.5 * size.y();
}

HeightField::HeightField(const HeightFieldParams& params, std::uint64_t seed) : params_(params) {
  const Eigen::Vector2d extent = params.max - params.min;
  if (!(params.resolution > 0.0) || !(extent.minCoeff() > 0.0)) {
    throw SimError("ground: needs resolution > 0 and max > min (resolution " +
                   std::to_string(params.resolution) + ")");
  }
  nx_ = static_cast<int>(std::ceil(extent.x() / params.resolution));
  ny_ = static_cast<int>(std::ceil(extent.y() / params.resolution));
  if (static_cast<double>(nx_) * ny_ > 4e7) {
    throw SimError("ground: grid of " + std::to_string(nx_) + " x " + std::to_string(ny_) +
                   " cells is too large; raise the resolution");
  }
  Rng rng(seed);
  heights_.resize(static_cast<size_t>(nx_ + 1) * (ny_ + 1));
  for (int j = 0; j <= ny_; ++j) {
    for (int i = 0; i <= nx_; ++i) {
      const double x = params.min.x() + i * params.resolution;
      const double y = params.min.y() + j * params.resolution;
      heights_[static_cast<size_t>(j) * (nx_ + 1) + i] =
          TerrainHeight(params.terrain, x, y) + params.roughness * rng.Normal();
    }
  }
  void_.assign(static_cast<size_t>(nx_) * ny_, 0);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const Eigen::Vector2d c = params.min + Eigen::Vector2d(i + 0.5, j + 0.5) * params.resolution;
      for (const GroundRegion& r : params.voids) {
        if (r.Contains(c)) void_[static_cast<size_t>(j) * nx_ + i] = 1;
      }
    }
  }
  bx_ = (nx_ + kBlock - 1) / kBlock;
  by_ = (ny_ + kBlock - 1) / kBlock;
  block_range_.assign(static_cast<size_t>(bx_) * by_, Eigen::Vector2d(kInf, -kInf));
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      if (CellVoid(i, j)) continue;
      Eigen::Vector2d& r = block_range_[static_cast<size_t>(j / kBlock) * bx_ + i / kBlock];
      for (int dj = 0; dj <= 1; ++dj) {
        for (int di = 0; di <= 1; ++di) {
          r.x() = std::min(r.x(), Vertex(i + di, j + dj));
          r.y() = std::max(r.y(), Vertex(i + di, j + dj));
        }
      }
    }
  }
}

double HeightField::HeightAt(double x, double y) const {
  if (empty()) return std::numeric_limits<double>::quiet_NaN();
  const double u = (x - params_.min.x()) / params_.resolution;
  const double v = (y - params_.min.y()) / params_.resolution;
  const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_ || CellVoid(i, j)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double fu = u - i, fv = v - j;
  // The same split as the triangles: diagonal from (i, j) to (i+1, j+1).
  const double h00 = Vertex(i, j), h10 = Vertex(i + 1, j), h01 = Vertex(i, j + 1),
               h11 = Vertex(i + 1, j + 1);
  if (fu >= fv) return h00 + fu * (h10 - h00) + fv * (h11 - h10);
  return h00 + fv * (h01 - h00) + fu * (h11 - h01);
}

bool HeightField::IntersectCell(const Ray& ray, int i, int j, double t_min, double t_max,
                                SurfaceHit* hit) const {
  if (CellVoid(i, j)) return false;
  const double h00 = Vertex(i, j), h10 = Vertex(i + 1, j), h01 = Vertex(i, j + 1),
               h11 = Vertex(i + 1, j + 1);
  const double lo = std::min({h00, h10, h01, h11}), hi = std::max({h00, h10, h01, h11});
  if (!HeightOverlaps(ray, t_min, t_max, lo, hi)) return false;
  const double r = params_.resolution;
  const double x0 = params_.min.x() + i * r, y0 = params_.min.y() + j * r;
  const Eigen::Vector3d p00(x0, y0, h00), p10(x0 + r, y0, h10), p01(x0, y0 + r, h01),
      p11(x0 + r, y0 + r, h11);
  // Slightly widened interval: the DDA's cell bounds and the triangle edges may round apart.
  const double pad = 1e-9;
  SurfaceHit a, b;
  const bool ha = IntersectTriangle(ray, p00, p10, p11, t_min - pad, t_max + pad, &a);
  const bool hb = IntersectTriangle(ray, p00, p11, p01, t_min - pad, t_max + pad, &b);
  if (!ha && !hb) return false;
  *hit = (ha && (!hb || a.t <= b.t)) ? a : b;
  return true;
}

bool HeightField::MarchBlock(const Ray& ray, int bi, int bj, double t0, double t1, double t_max,
                             SurfaceHit* hit) const {
  const double cell = params_.resolution;
  const Eigen::Vector2d origin = params_.min + Eigen::Vector2d(bi * kBlock, bj * kBlock) * cell;
  const int ni = std::min(kBlock, nx_ - bi * kBlock), nj = std::min(kBlock, ny_ - bj * kBlock);
  bool found = false;
  MarchGrid(ray, origin, cell, ni, nj, t0, t1, [&](int i, int j, double a, double b) {
    if (IntersectCell(ray, bi * kBlock + i, bj * kBlock + j, a, std::min(b, t_max), hit)) {
      found = hit->t > 0.0 && hit->t < t_max;
    }
    return found;
  });
  return found;
}

bool HeightField::Intersect(const Ray& ray, double t_min, double t_max, SurfaceHit* hit) const {
  if (empty()) return false;
  const Eigen::Vector3d inv = ray.dir.cwiseInverse();
  const Eigen::Vector3d lo(params_.min.x(), params_.min.y(), -kInf);
  const Eigen::Vector3d hi(params_.max.x(), params_.max.y(), kInf);
  double t0, t1;
  if (!IntersectAabb(ray.origin, inv, lo, hi, t_min, t_max, &t0, &t1)) return false;
  const double block = params_.resolution * kBlock;
  bool found = false;
  MarchGrid(ray, params_.min, block, bx_, by_, t0, t1, [&](int bi, int bj, double a, double b) {
    const Eigen::Vector2d& range = block_range_[static_cast<size_t>(bj) * bx_ + bi];
    if (range.x() > range.y() || !HeightOverlaps(ray, a, b, range.x(), range.y())) return false;
    found = MarchBlock(ray, bi, bj, a, b, t_max, hit);
    return found;
  });
  return found && hit->t > t_min;
}

}  // namespace ealio::sim
