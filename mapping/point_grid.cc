#include "mapping/point_grid.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "mapping/mapping_error.h"

namespace ealio::mapping {
namespace {

// Keys as integers of the same order (x, then y, then z), so that sorting compares integers:
// each coordinate relative to the smallest of the set, in 21 bits. Valid() is false when the
// set spans 2^21 cells or more along an axis.
class KeyPacker {
 public:
  explicit KeyPacker(const std::vector<VoxelKey>& keys) {
    if (keys.empty()) return;
    lo_ = keys[0];
    VoxelKey hi = keys[0];
    for (const VoxelKey& k : keys) {
      lo_ = {std::min(lo_.x, k.x), std::min(lo_.y, k.y), std::min(lo_.z, k.z)};
      hi = {std::max(hi.x, k.x), std::max(hi.y, k.y), std::max(hi.z, k.z)};
    }
    valid_ = Fits(lo_.x, hi.x) && Fits(lo_.y, hi.y) && Fits(lo_.z, hi.z);
  }
  bool Valid() const { return valid_; }
  std::uint64_t Pack(const VoxelKey& k) const {
    return (Offset(k.x, lo_.x) << (2 * kBits)) | (Offset(k.y, lo_.y) << kBits) | Offset(k.z, lo_.z);
  }

 private:
  static constexpr int kBits = 21;
  static bool Fits(std::int32_t lo, std::int32_t hi) {
    return std::int64_t{hi} - lo < (std::int64_t{1} << kBits);
  }
  static std::uint64_t Offset(std::int32_t v, std::int32_t lo) {
    return static_cast<std::uint64_t>(std::int64_t{v} - lo);
  }
  VoxelKey lo_;
  bool valid_ = true;
};

}  // namespace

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
  const std::vector<std::int32_t> by_key = CellsInKeyOrder();
  std::vector<std::int32_t> rank(by_key.size());
  std::vector<std::int32_t> counts(by_key.size());
  std::vector<VoxelKey> keys(by_key.size());
  for (std::size_t r = 0; r < by_key.size(); ++r) {
    rank[by_key[r]] = static_cast<std::int32_t>(r);
    keys[r] = cell_keys_[by_key[r]];
    counts[r] = (*count)[by_key[r]];
  }
  cell_keys_.swap(keys);
  count->swap(counts);
  for (std::int32_t& c : *cell_of) {
    if (c >= 0) c = rank[c];
  }
  for (std::int32_t& c : table_) {
    if (c >= 0) c = rank[c];
  }
}

std::vector<std::int32_t> PointGrid::CellsInKeyOrder() const {
  const std::size_t n = cell_keys_.size();
  std::vector<std::int32_t> order(n);
  const KeyPacker packer(cell_keys_);
  if (!packer.Valid()) {  // slower (the keys are chased through memory), for huge spans only
    for (std::size_t c = 0; c < n; ++c) order[c] = static_cast<std::int32_t>(c);
    std::sort(order.begin(), order.end(),
              [this](std::int32_t a, std::int32_t b) { return cell_keys_[a] < cell_keys_[b]; });
    return order;
  }
  // Keys are unique, so sorting by the packed key alone orders the cells.
  std::vector<std::pair<std::uint64_t, std::int32_t>> packed(n);
  for (std::size_t c = 0; c < n; ++c) {
    packed[c] = {packer.Pack(cell_keys_[c]), static_cast<std::int32_t>(c)};
  }
  std::sort(packed.begin(), packed.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t r = 0; r < n; ++r) order[r] = packed[r].second;
  return order;
}

std::uint64_t PointGrid::Slot(const VoxelKey& key) const {
  std::uint64_t h = HashKey(key) & table_mask_;
  while (table_[h] >= 0 && cell_keys_[table_[h]] != key) h = (h + 1) & table_mask_;
  return h;
}

int PointGrid::FindCell(const VoxelKey& key) const { return table_[Slot(key)]; }

}  // namespace ealio::mapping
