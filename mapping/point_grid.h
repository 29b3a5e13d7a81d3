// A uniform grid over one scan's points, for neighbour searches without a k-d tree: the
// points grouped by cell (cells in key order, points in index order within a cell), an
// open-addressing table from cell key to cell and another from column (x, y) to its first
// cell. Built once per scan; queries allocate nothing.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mapping/voxel_key.h"

namespace ealio::mapping {

class PointGrid {
 public:
  // Non-finite points are left out of every cell. Throws MappingError on a non-positive or
  // non-finite cell size. `points` must outlive the grid.
  PointGrid(const std::vector<Eigen::Vector3d>& points, double cell_size);

  double cell_size() const { return cell_size_; }
  int num_cells() const { return static_cast<int>(cell_keys_.size()); }
  const VoxelKey& cell_key(int cell) const { return cell_keys_[cell]; }
  // The indices (into the constructor's points) of the points of `cell`, ascending.
  const std::int32_t* cell_begin(int cell) const { return order_.data() + cell_start_[cell]; }
  const std::int32_t* cell_end(int cell) const { return order_.data() + cell_start_[cell + 1]; }
  int cell_count(int cell) const { return cell_start_[cell + 1] - cell_start_[cell]; }
  const Eigen::Vector3d& point(std::int32_t index) const { return (*points_)[index]; }

  bool KeyOfPoint(const Eigen::Vector3d& p, VoxelKey* key) const {
    return KeyOf(p, inv_cell_size_, key);
  }
  // The cell holding `key`, or -1.
  int FindCell(const VoxelKey& key) const;

  // Calls f(index) for every point in the 3x3x3 block of cells around p's cell, i.e. every
  // point within cell_size of p at least.
  template <typename F>
  void ForEachNeighbor(const Eigen::Vector3d& p, F&& f) const {
    ForEachNeighborCell(p, [&](int cell) { ForEachPointOf(cell, f); });
  }
  // Calls f(cell) for every occupied cell of that block, in key order.
  template <typename F>
  void ForEachNeighborCell(const Eigen::Vector3d& p, F&& f) const {
    VoxelKey key;
    if (!KeyOfPoint(p, &key)) return;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        ForEachCellInColumn(key.x + dx, key.y + dy, key.z - 1, key.z + 1, f);
      }
    }
  }

  // Calls f(index) for every point of the cells overlapping the cube [p - r, p + r]^3 (every
  // point within r of p, and some beyond). Touches 8 to 27 cells when r <= cell_size.
  template <typename F>
  void ForEachInCube(const Eigen::Vector3d& p, double r, F&& f) const {
    VoxelKey lo, hi;
    const Eigen::Vector3d d = Eigen::Vector3d::Constant(r);
    if (!KeyOfPoint(p - d, &lo) || !KeyOfPoint(p + d, &hi)) return;
    for (int x = lo.x; x <= hi.x; ++x) {
      for (int y = lo.y; y <= hi.y; ++y) {
        ForEachCellInColumn(x, y, lo.z, hi.z, [&](int cell) { ForEachPointOf(cell, f); });
      }
    }
  }

 private:
  template <typename F>
  void ForEachPointOf(int cell, F&& f) const {
    for (const std::int32_t* it = cell_begin(cell); it != cell_end(cell); ++it) f(*it);
  }
  // Calls f(cell) for the occupied cells (x, y, z0..z1), ascending z. Cells are in key order,
  // so a column's cells follow each other: one look-up finds the column, whatever the number
  // of its cells (or of the empty cells of the range).
  template <typename F>
  void ForEachCellInColumn(int x, int y, int z0, int z1, F&& f) const {
    const int n = num_cells();
    for (int cell = FindColumn(x, y); cell >= 0 && cell < n; ++cell) {
      const VoxelKey& k = cell_keys_[cell];
      if (!InColumn(k, x, y) || k.z > z1) break;
      if (k.z >= z0) f(cell);
    }
  }
  static bool InColumn(const VoxelKey& k, int x, int y) { return k.x == x && k.y == y; }
  // The first cell (lowest z) of column (x, y), or -1.
  int FindColumn(int x, int y) const;
  // Fills the column table from the sorted cells.
  void IndexColumns();
  // The table slot holding `key`'s cell, or the empty slot where it would go.
  std::uint64_t Slot(const VoxelKey& key) const;
  // Renumbers the cells (keys, counts, the points' cells and the table) in key order.
  void SortCellsByKey(std::vector<std::int32_t>* cell_of, std::vector<std::int32_t>* count);
  // The cells, ordered by key.
  std::vector<std::int32_t> CellsInKeyOrder() const;

  const std::vector<Eigen::Vector3d>* points_;
  double cell_size_;
  double inv_cell_size_;
  std::vector<VoxelKey> cell_keys_;       // sorted
  std::vector<std::int32_t> cell_start_;  // num_cells + 1 offsets into order_
  std::vector<std::int32_t> order_;       // point indices grouped by cell
  std::vector<std::int32_t> table_;       // open addressing: cell index or -1
  std::uint64_t table_mask_ = 0;
  std::vector<std::int32_t> column_table_;  // open addressing: a column's first cell or -1
  std::uint64_t column_mask_ = 0;
};

}  // namespace ealio::mapping
