// Bvh::Traverse, inline for speed (the hit callback is inlined into the loop).
#pragma once

#include "sim/primitives.h"

namespace ealio::sim {

template <typename Hit>
void Bvh::Traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                   double* t_max, Hit hit) const {
  if (nodes_.empty()) return;
  const Eigen::Vector3d inv = dir.cwiseInverse();
  // Each stack entry keeps the parameter where the ray enters its box, so a node that lies
  // beyond the nearest hit found meanwhile is dropped without re-testing its box.
  std::uint32_t stack[64];
  double entry[64];
  int top = 0;
  double a, b;
  if (!IntersectAabb(origin, inv, nodes_[0].box.min, nodes_[0].box.max, t_min, *t_max, &a, &b)) {
    return;
  }
  stack[top] = 0, entry[top++] = a;
  while (top > 0) {
    --top;
    if (entry[top] > *t_max) continue;
    const Node& node = nodes_[stack[top]];
    if (node.count > 0) {
      for (std::uint32_t k = 0; k < node.count; ++k) hit(items_[node.first + k], t_min, t_max);
      continue;
    }
    // Push the farther child first so the nearer one is visited first.
    const std::uint32_t left = static_cast<std::uint32_t>(&node - nodes_.data()) + 1;
    const std::uint32_t right = node.first;
    double la, lb, ra, rb;
    (void)lb, (void)rb;
    const bool hl = IntersectAabb(origin, inv, nodes_[left].box.min, nodes_[left].box.max, t_min,
                                  *t_max, &la, &lb);
    const bool hr = IntersectAabb(origin, inv, nodes_[right].box.min, nodes_[right].box.max, t_min,
                                  *t_max, &ra, &rb);
    if (hl && hr) {
      if (la <= ra) {
        stack[top] = right, entry[top++] = ra;
        stack[top] = left, entry[top++] = la;
      } else {
        stack[top] = left, entry[top++] = la;
        stack[top] = right, entry[top++] = ra;
      }
    } else if (hl) {
      stack[top] = left, entry[top++] = la;
    } else if (hr) {
      stack[top] = right, entry[top++] = ra;
    }
  }
}

}  // namespace ealio::sim
