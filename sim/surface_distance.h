// The distance from a world point to the nearest true surface of a scene: the ground's
// triangles and every primitive (boxes, cylinders, spheres, the vegetation scatterers too,
// whatever their return probability). It is what a map point should be near if the map were
// exact, so map accuracy is measured against it (eval/map_eval.h).
//
// Culling: the primitives' bounding boxes are binned into a uniform 3-D grid searched in
// growing shells of cells around the query until a shell cannot hold anything nearer; the
// ground is searched over the cells within the best distance so far, which starts at the
// vertical height difference (a true distance to a point of the mesh, so a bound).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim/scene.h"

namespace ealio::sim {

struct SurfaceDistanceParams {
  // Distances are exact up to this and reported as this beyond it (a map point metres from
  // every surface is a ghost whatever its exact distance; the cap bounds the search).
  double max_distance = 5.0;  // m
  double cell_size = 1.0;     // m, edge of the primitive grid's cells (grown for huge scenes)
};

// Unsigned distances to the surface of one shape (inside or outside alike).
double DistanceToSphere(const Eigen::Vector3d& p, const Eigen::Vector3d& center, double radius);
// A box of half extents `half` centred at `center`, yawed about z as in IntersectBox.
double DistanceToBox(const Eigen::Vector3d& p, const Eigen::Vector3d& center,
                     const Eigen::Vector3d& half, double cos_yaw, double sin_yaw);
// The cylinder of IntersectCylinder: the tube and, with `capped`, the two end discs.
double DistanceToCylinder(const Eigen::Vector3d& p, const Eigen::Vector3d& base,
                          const Eigen::Vector3d& axis, double radius, double length, bool capped);
double DistanceToTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);
double DistanceToPrimitive(const Eigen::Vector3d& p, const Primitive& primitive);

class SurfaceDistance {
 public:
  // Keeps a reference to `scene`, which must outlive this object. Throws SimError on a
  // non-positive max_distance or cell_size.
  explicit SurfaceDistance(const Scene& scene,
                           const SurfaceDistanceParams& params = SurfaceDistanceParams());

  // The distance to the nearest surface, capped at params().max_distance.
  double Distance(const Eigen::Vector3d& p_world) const;
  std::vector<double> Distances(const std::vector<Eigen::Vector3d>& points_world) const;

  const SurfaceDistanceParams& params() const { return params_; }

 private:
  struct GridIndex {
    int x = 0, y = 0, z = 0;
  };
  void BuildGrid();
  GridIndex CellOf(const Eigen::Vector3d& p) const;
  // Lowers *best with the primitives binned into cell (i, j, k).
  void VisitCell(const Eigen::Vector3d& p, int i, int j, int k, double* best) const;
  // Lowers *best with the primitives of every cell in the shell at Chebyshev radius r.
  void VisitShell(const Eigen::Vector3d& p, const GridIndex& c, int r, double* best) const;
  void PrimitiveDistance(const Eigen::Vector3d& p, double* best) const;
  void GroundDistance(const Eigen::Vector3d& p, double* best) const;

  const Scene& scene_;
  SurfaceDistanceParams params_;
  double cell_ = 1.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::uint32_t> cell_begin_;  // CSR: items of cell c in [begin[c], begin[c+1])
  std::vector<std::uint32_t> cell_items_;
  std::vector<std::uint32_t> large_;  // primitives spanning too many cells: always checked
};

}  // namespace ealio::sim
