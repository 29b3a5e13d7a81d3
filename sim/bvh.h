// A bounding volume hierarchy over axis-aligned boxes: binned surface-area-heuristic build,
// flat node array, nearest-first stack traversal. The caller's intersection callback sees
// the candidate indices and shrinks the search interval as it finds hits.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace ealio::sim {

struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-1e300);
  void Extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void Extend(const Aabb& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  double HalfArea() const;
};

class Bvh {
 public:
  void Build(const std::vector<Aabb>& boxes);

  // Calls `hit(index, t_min, *t_max)` for every item whose box the ray enters within
  // (t_min, *t_max), nearest boxes first; `hit` returns true and lowers *t_max when the
  // item is hit closer.
  template <typename Hit>
  void Traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                double* t_max, Hit hit) const;

  size_t size() const { return nodes_.size(); }

 private:
  struct Node {
    Aabb box;
    std::uint32_t first = 0;  // first item (leaf) or right child (inner; left child is +1)
    std::uint32_t count = 0;  // items in a leaf, 0 for an inner node
  };
  std::uint32_t BuildRange(const std::vector<Aabb>& boxes, std::uint32_t begin, std::uint32_t end);

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> items_;
};

}  // namespace ealio::sim

#include "sim/bvh_inl.h"
