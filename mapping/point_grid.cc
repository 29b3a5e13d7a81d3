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
  // Load factor <= 1/2 keeps linear probing short (a cell per point at most).
  std::size_t table_size = 16;
  while (table_size < 2 * points.size()) table_size *= 2;
  table_.assign(table_size, -1);
  table_mask_ = table_size - 1;

  // Grouping by hashing, then a counting sort: linear in the points, where sorting them by
  // key was the largest part of building the grid. Only the (far fewer) cells are sorted,
  // so that the layout does not depend on the order of the input points.
  std::vector<std::int32_t> cell_of(points.size(), -1);
  std::vector<std::int32_t> count;
  for (std::size_t i = 0; i < points.size(); ++i) {
    VoxelKey key;
    if (!KeyOfPoint(points[i], &key)) continue;
    const std::uint64_t h = Slot(key);
    if (table_[h] < 0) {
      table_[h] = num_cells();
      cell_keys_.push_back(key);
      count.push_back(0);
    }
    cell_of[i] = table_[h];
    ++count[table_[h]];
  }
  SortCellsByKey(&cell_of, &count);
  cell_start_.assign(cell_keys_.size() + 1, 0);
  for (std::size_t c = 0; c < count.size(); ++c) cell_start_[c + 1] = cell_start_[c] + count[c];
  order_.resize(cell_start_.back());
  std::vector<std::int32_t> next(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (cell_of[i] >= 0) order_[next[cell_of[i]]++] = static_cast<std::int32_t>(i);
  }
}

void PointGrid::SortCellsByKey(std::vector<std::int32_t>* cell_of,
                               std::vector<std::int32_t>* count) {
  // Keys are unique, so sorting (key, cell) pairs orders the cells; the pairs keep the keys at
  // hand, where sorting cell numbers by cell_keys_[cell] would chase them through memory.
  std::vector<std::pair<VoxelKey, std::int32_t>> by_key(cell_keys_.size());
  for (std::size_t c = 0; c < by_key.size(); ++c) {
    by_key[c] = {cell_keys_[c], static_cast<std::int32_t>(c)};
  }
  std::sort(by_key.begin(), by_key.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::int32_t> rank(by_key.size());
  std::vector<std::int32_t> counts(by_key.size());
  for (std::size_t r = 0; r < by_key.size(); ++r) {
    rank[by_key[r].second] = static_cast<std::int32_t>(r);
    cell_keys_[r] = by_key[r].first;
    counts[r] = (*count)[by_key[r].second];
  }
  count->swap(counts);
  for (std::int32_t& c : *cell_of) {
    if (c >= 0) c = rank[c];
  }
  for (std::int32_t& c : table_) {
    if (c >= 0) c = rank[c];
  }
}

std::uint64_t PointGrid::Slot(const VoxelKey& key) const {
  std::uint64_t h = HashKey(key) & table_mask_;
  while (table_[h] >= 0 && cell_keys_[table_[h]] != key) h = (h + 1) & table_mask_;
  return h;
}

int PointGrid::FindCell(const VoxelKey& key) const { return table_[Slot(key)]; }

}  // namespace ealio::mapping
