#include "mapping/point_grid.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "mapping/mapping_error.h"

namespace ealio::mapping {
namespace {

// Keys as integers of the same order (x, then y, then z), so that sorting compares integers:
// each coordinate relative to the smallest of the set, in as many bits as the set's extent
// along that axis needs. Valid() is false when the three need more than 63 bits.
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
    shift_y_ = BitsFor(lo_.z, hi.z);
    shift_x_ = shift_y_ + BitsFor(lo_.y, hi.y);
    bits_ = shift_x_ + BitsFor(lo_.x, hi.x);
  }
  bool Valid() const { return bits_ <= 63; }
  int bits() const { return bits_; }
  std::uint64_t Pack(const VoxelKey& k) const {
    return (Offset(k.x, lo_.x) << shift_x_) | (Offset(k.y, lo_.y) << shift_y_) | Offset(k.z, lo_.z);
  }

 private:
  static int BitsFor(std::int32_t lo, std::int32_t hi) {
    int bits = 0;
    for (std::uint64_t span = Offset(hi, lo); span != 0; span >>= 1) ++bits;
    return bits;
  }
  static std::uint64_t Offset(std::int32_t v, std::int32_t lo) {
    return static_cast<std::uint64_t>(std::int64_t{v} - lo);
  }
  VoxelKey lo_;
  int shift_y_ = 0, shift_x_ = 0, bits_ = 0;
};

// Sorts (packed key, index) pairs by key, least significant digit first: a few linear passes
// over the array where a comparison sort took log2(n) of them. Stable.
void RadixSortByKey(int key_bits, std::vector<std::pair<std::uint64_t, std::int32_t>>* items) {
  constexpr int kDigitBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
  std::vector<std::pair<std::uint64_t, std::int32_t>> buffer(items->size());
  std::vector<std::size_t> start(kBuckets);
  for (int shift = 0; shift < key_bits; shift += kDigitBits) {
    std::fill(start.begin(), start.end(), 0);
    for (const auto& it : *items) ++start[(it.first >> shift) & (kBuckets - 1)];
    std::size_t offset = 0;
    for (std::size_t& s : start) offset += std::exchange(s, offset);
    for (const auto& it : *items) buffer[start[(it.first >> shift) & (kBuckets - 1)]++] = it;
    items->swap(buffer);
  }
}

// Below this many cells a comparison sort is as fast as the radix passes.
constexpr std::size_t kRadixSortMinCells = 512;

std::uint64_t HashColumn(std::int32_t x, std::int32_t y) { return HashKey({x, y, 0}); }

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
  IndexColumns();
}

void PointGrid::IndexColumns() {
  const auto starts_column = [this](int c) {
    return c == 0 || !InColumn(cell_keys_[c - 1], cell_keys_[c].x, cell_keys_[c].y);
  };
  std::size_t columns = 0;
  for (int c = 0; c < num_cells(); ++c) columns += starts_column(c);
  std::size_t size = 16;
  while (size < 2 * columns) size *= 2;
  column_table_.assign(size, -1);
  column_mask_ = size - 1;
  for (int c = 0; c < num_cells(); ++c) {
    if (!starts_column(c)) continue;
    std::uint64_t h = HashColumn(cell_keys_[c].x, cell_keys_[c].y) & column_mask_;
    while (column_table_[h] >= 0) h = (h + 1) & column_mask_;
    column_table_[h] = c;
  }
}

int PointGrid::FindColumn(int x, int y) const {
  for (std::uint64_t h = HashColumn(x, y) & column_mask_;; h = (h + 1) & column_mask_) {
    const std::int32_t c = column_table_[h];
    if (c < 0 || InColumn(cell_keys_[c], x, y)) return c;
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
  if (n >= kRadixSortMinCells) {
    RadixSortByKey(packer.bits(), &packed);
  } else {
    std::sort(packed.begin(), packed.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
  }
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
