#include "sim/bvh.h"

#include <algorithm>
#include <array>

namespace ealio::sim {
namespace {

constexpr std::uint32_t kLeafSize = 4;
constexpr int kBins = 16;

Eigen::Vector3d Centroid(const Aabb& b) { return 0.5 * (b.min + b.max); }

}  // namespace

double Aabb::HalfArea() const {
  const Eigen::Vector3d d = (max - min).cwiseMax(0.0);
  return d.x() * d.y() + d.y() * d.z() + d.z() * d.x();
}

void Bvh::Build(const std::vector<Aabb>& boxes) {
  nodes_.clear();
  items_.resize(boxes.size());
  for (std::uint32_t i = 0; i < items_.size(); ++i) items_[i] = i;
  if (boxes.empty()) return;
  nodes_.reserve(2 * boxes.size());
  BuildRange(boxes, 0, static_cast<std::uint32_t>(boxes.size()));
}

// Builds the subtree of items_[begin, end) and returns its node index. The split plane is
// chosen by the binned surface-area heuristic along the widest centroid axis; ties and
// degenerate bins fall back to the median, so the depth stays logarithmic.
std::uint32_t Bvh::BuildRange(const std::vector<Aabb>& boxes, std::uint32_t begin,
                              std::uint32_t end) {
  const std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Aabb box, centroids;
  for (std::uint32_t k = begin; k < end; ++k) {
    box.Extend(boxes[items_[k]]);
    centroids.Extend(Centroid(boxes[items_[k]]));
  }
  nodes_[index].box = box;
  const std::uint32_t n = end - begin;
  const Eigen::Vector3d extent = centroids.max - centroids.min;
  int axis;
  const double width = extent.maxCoeff(&axis);
  if (n <= kLeafSize || width <= 0.0) {
    nodes_[index].first = begin;
    nodes_[index].count = n;
    return index;
  }
  auto bin_of = [&](std::uint32_t item) {
    const double c = Centroid(boxes[item])[axis];
    return std::min(kBins - 1, static_cast<int>(kBins * (c - centroids.min[axis]) / width));
  };
  std::array<Aabb, kBins> bin_box;
  std::array<std::uint32_t, kBins> bin_count{};
  for (std::uint32_t k = begin; k < end; ++k) {
    const int b = bin_of(items_[k]);
    bin_box[b].Extend(boxes[items_[k]]);
    ++bin_count[b];
  }
  // Cost of splitting after bin s: area-weighted counts on both sides.
  std::array<double, kBins> left_cost{};
  Aabb acc;
  std::uint32_t cnt = 0;
  for (int s = 0; s < kBins - 1; ++s) {
    acc.Extend(bin_box[s]);
    cnt += bin_count[s];
    left_cost[s] = cnt > 0 ? acc.HalfArea() * cnt : 0.0;
  }
  acc = Aabb();
  cnt = 0;
  double best = 1e300;
  int best_split = -1;
  for (int s = kBins - 1; s > 0; --s) {
    acc.Extend(bin_box[s]);
    cnt += bin_count[s];
    const double cost = left_cost[s - 1] + (cnt > 0 ? acc.HalfArea() * cnt : 0.0);
    if (cnt > 0 && cnt < n && cost < best) best = cost, best_split = s;
  }
  std::uint32_t mid;
  if (best_split < 0) {
    mid = begin + n / 2;
    std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                     [&](std::uint32_t x, std::uint32_t y) {
                       return Centroid(boxes[x])[axis] < Centroid(boxes[y])[axis];
                     });
  } else {
    mid = static_cast<std::uint32_t>(
        std::stable_partition(items_.begin() + begin, items_.begin() + end,
                              [&](std::uint32_t item) { return bin_of(item) < best_split; }) -
        items_.begin());
  }
  BuildRange(boxes, begin, mid);  // the left child is index + 1
  const std::uint32_t right = BuildRange(boxes, mid, end);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

}  // namespace ealio::sim
