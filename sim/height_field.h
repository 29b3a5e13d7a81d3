// The ground: a regular grid of vertex heights (the smooth terrain plus seeded roughness),
// two triangles per cell, cells that are voids (water, the gap under a bridge) return
// nothing. Rays are marched through the cells with a 2-D DDA over coarse blocks whose height
// range is stored, so that a ray above the ground skips a block in one step.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim/primitives.h"
#include "sim/terrain.h"

namespace ealio::sim {

// An axis-aligned or yawed rectangle of the ground plane.
struct GroundRegion {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // full extents
  double yaw = 0.0;                                // rad
  bool Contains(const Eigen::Vector2d& xy) const;
};

struct HeightFieldParams {
  Eigen::Vector2d min = Eigen::Vector2d(-50.0, -50.0);
  Eigen::Vector2d max = Eigen::Vector2d(50.0, 50.0);
  double resolution = 0.5;  // m, cell size
  double roughness = 0.02;  // m, standard deviation of the per-vertex height noise
  TerrainParams terrain;
  std::vector<GroundRegion> voids;
};

class HeightField {
 public:
  // Throws SimError on a bad extent or resolution. `seed` draws the roughness.
  HeightField(const HeightFieldParams& params, std::uint64_t seed);
  HeightField() = default;

  bool empty() const { return nx_ == 0; }
  // Nearest hit in (t_min, t_max) of a ray with the non-void ground triangles.
  bool Intersect(const Ray& ray, double t_min, double t_max, SurfaceHit* hit) const;
  // The mesh height at (x, y) (NaN outside the grid or over a void).
  double HeightAt(double x, double y) const;
  const HeightFieldParams& params() const { return params_; }

 private:
  static constexpr int kBlock = 8;  // cells per coarse block side
  double Vertex(int i, int j) const { return heights_[static_cast<size_t>(j) * (nx_ + 1) + i]; }
  bool CellVoid(int i, int j) const { return void_[static_cast<size_t>(j) * nx_ + i] != 0; }
  bool IntersectCell(const Ray& ray, int i, int j, double t_min, double t_max,
                     SurfaceHit* hit) const;
  bool MarchBlock(const Ray& ray, int bi, int bj, double t0, double t1, double t_max,
                  SurfaceHit* hit) const;

  HeightFieldParams params_;
  int nx_ = 0, ny_ = 0;                       // cells
  int bx_ = 0, by_ = 0;                       // blocks
  std::vector<double> heights_;               // (nx+1) x (ny+1) vertices
  std::vector<std::uint8_t> void_;            // nx x ny cells
  std::vector<Eigen::Vector2d> block_range_;  // min/max height of each block
};

}  // namespace ealio::sim
