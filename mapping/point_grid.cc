#include "mapping/point_grid.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "mapping/mapping_error.h"

namespace ealio::mapping {

PointGrid::PointGrid(const std::vector<Eigen::Vector3d>& points, double cell_size)
    : points_(&points), cell_size_(cell_size) {
  if (!(std::isfinite(cell_size) && cell_size > 0.0)) {
    throw MappingError("PointGrid: cell size must be positive and finite, got " +
                       std::to_string(cell_size));
  }
  inv_cell_size_ = 1.0 / cell_size;
  std::vector<std::pair<VoxelKey, std::int32_t>> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    VoxelKey key;
    if (KeyOfPoint(points[i], &key)) keyed.emplace_back(key, static_cast<std::int32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second < b.second;
  });
  order_.reserve(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      cell_keys_.push_back(keyed[i].first);
      cell_start_.push_back(static_cast<std::int32_t>(i));
    }
    order_.push_back(keyed[i].second);
  }
  cell_start_.push_back(static_cast<std::int32_t>(order_.size()));

  // Load factor <= 1/2 keeps linear probing short.
  std::size_t table_size = 16;
  while (table_size < 2 * cell_keys_.size()) table_size *= 2;
  table_.assign(table_size, -1);
  table_mask_ = table_size - 1;
  for (int c = 0; c < num_cells(); ++c) {
    std::uint64_t h = HashKey(cell_keys_[c]) & table_mask_;
    while (table_[h] >= 0) h = (h + 1) & table_mask_;
    table_[h] = c;
  }
}

int PointGrid::FindCell(const VoxelKey& key) const {
  for (std::uint64_t h = HashKey(key) & table_mask_;; h = (h + 1) & table_mask_) {
    const std::int32_t c = table_[h];
    if (c < 0) return -1;
    if (cell_keys_[c] == key) return c;
  }
}

}  // namespace ealio::mapping
