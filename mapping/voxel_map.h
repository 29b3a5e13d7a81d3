// The incremental voxel map scans are matched against (iG-LIO's map, with the update rules of
// the paper's Sec. III-C).
//
// Table design. Two fixed arrays, both allocated once in the constructor:
//  * a bucket array of `num_buckets` entries; voxel key k lives in bucket HashKey(k) mod
//    num_buckets, and a bucket holds at most one voxel (direct-mapped);
//  * a pool of `capacity` voxels (with their point storage), linked in least-recently-used
//    order.
// A new voxel whose bucket already holds a voxel with a different key is a HASH COLLISION: the
// old voxel is removed and the new one takes its place and its storage (rule 1 of Sec. III-C).
// A new voxel whose bucket is empty while the pool is full triggers LRU EVICTION: the voxel
// least recently changed by Insert is removed (its bucket emptied) and its storage reused. So
// collisions depend on the hash and the bucket count (about size/num_buckets of new voxels
// collide), eviction only on the capacity; memory never grows after construction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "mapping/huge_page_allocator.h"
#include "mapping/voxel.h"
#include "mapping/voxel_key.h"

namespace ealio::mapping {

struct VoxelMapParams {
  double voxel_size = 0.5;  // m, edge of a voxel
  // Voxels held at most. At the defaults a voxel costs about 0.65 kB (BytesPerVoxel()), held
  // once the voxel is first used.
  int capacity = 200000;
  // Bucket count; collisions replace voxels, so it is kept well above the capacity
  // (4 bytes a bucket). Any positive value works; 1 makes every new voxel collide.
  int num_buckets = 1 << 22;
  int max_points_per_voxel = 20;  // once full, a voxel changes only by range (iG-LIO uses 50)
  int min_points_for_covariance = 6;
  // A point closer than this (m) to a point its voxel holds is not added (0: every point is).
  // A scan's points lie densely along its scan lines; without spacing a voxel fills with the
  // first scan's few lines, and five neighbours on one line fit any plane through it.
  double min_point_spacing = 0.0;
  // A full voxel takes a new point in place of the one it holds that was measured from
  // farthest, when the new one was measured from at most 1 / replace_range_ratio of that range
  // and by a later Insert call (0: off, a full voxel keeps its points). The first views of a
  // surface are often its farthest, sparsest and noisiest; without this they fill its voxels
  // for good. Needs the sensor's position (Insert with an origin).
  double replace_range_ratio = 0.0;
  // Each point keeps the direction of the beam that measured it (4 bytes, from Insert's
  // origin): what a plane fit needs to take the range noise out of its neighbours
  // (CorrespondenceParams::range_sigma).
  bool keep_beams = false;
  // Eigenvalues (ascending: along the normal first) of the regularised covariance, m^2.
  Eigen::Vector3d plane_eigenvalues{1e-3, 1.0, 1.0};
};

// What the caller allows a scan to do to one voxel.
struct VoxelDecision {
  enum class Action { kInsert, kRefuse };
  Action action = Action::kInsert;
  double confidence = 1.0;  // q_v to store after the insert (ignored on kRefuse)
};

// Asked once per touched voxel per Insert call, before anything changes. `existing` is the
// voxel the points fall in, or nullptr when a voxel would be created (in an empty bucket, or
// replacing a colliding voxel of another key). kRefuse leaves the map exactly as it was (not
// even the LRU order changes). kInsert adds the points, stores `confidence` and marks the
// voxel used; a full voxel (Voxel::full()) takes no more points (but by a range trade,
// VoxelMapParams::replace_range_ratio), yet its confidence and stamp still follow the
// decision, so q_v keeps tracking the scans that observe it.
using VoxelDecider = std::function<VoxelDecision(const Voxel* existing)>;

// Whether an Insert call's points may trade with the points of full voxels
// (VoxelMapParams::replace_range_ratio).
enum class RangeTrade { kAllowed, kRefused };

// Counts of one Insert call. Voxel counts: created + replaced + updated + refused = voxels
// touched; `evicted` counts the creations that had to evict the LRU voxel.
struct InsertStats {
  int created = 0;   // new voxel in an empty bucket
  int replaced = 0;  // new voxel replacing a colliding one (hash collision)
  int evicted = 0;   // LRU voxels removed to make room
  int updated = 0;   // existing voxels allowed to take the points
  int refused = 0;   // voxels the decider refused (nothing changed)
  int points_added = 0;
  int points_capped = 0;     // not added: their voxel was full
  int points_crowded = 0;    // not added: within min_point_spacing of one their voxel holds
  int points_replacing = 0;  // added to a full voxel in place of a farther-measured point
  int points_rejected = 0;   // non-finite or out of the representable range: ignored
};

class VoxelMap {
 public:
  // Throws MappingError if a parameter is out of range.
  explicit VoxelMap(const VoxelMapParams& params = VoxelMapParams());
  VoxelMap(const VoxelMap&) = delete;  // voxels point into the map's own point pool
  VoxelMap& operator=(const VoxelMap&) = delete;
  VoxelMap(VoxelMap&&) = default;
  VoxelMap& operator=(VoxelMap&&) = default;

  // Adds world-frame points, grouped by voxel and the voxels visited in key order, so that
  // collisions and evictions do not depend on the order of the points; within a voxel the
  // points are taken in input order until it is full (then, with replace_range_ratio, they
  // may trade for farther-measured ones). Throws MappingError if the decider returns a
  // non-finite confidence (the voxels handled before it keep their update).
  InsertStats Insert(const std::vector<Eigen::Vector3d>& points_world, const VoxelDecider& decide);
  // The plain map update: every voxel takes the points; q_v stays 1.
  InsertStats Insert(const std::vector<Eigen::Vector3d>& points_world);
  // The same two, the points measured from `origin` (the sensor's world position): with
  // keep_beams each point keeps its beam's direction. With RangeTrade::kAllowed their ranges let a
  // full voxel replace a farther-measured point (replace_range_ratio); points inserted without an
  // origin or with kRefused are never replaced and never replace.
  InsertStats Insert(const std::vector<Eigen::Vector3d>& points_world,
                     const Eigen::Vector3d& origin, const VoxelDecider& decide,
                     RangeTrade trade = RangeTrade::kAllowed);
  InsertStats Insert(const std::vector<Eigen::Vector3d>& points_world,
                     const Eigen::Vector3d& origin, RangeTrade trade = RangeTrade::kAllowed);
  // Insert calls that had at least one point to place (every such call touches a voxel, so
  // it is the count of calls with created + replaced + updated + refused > 0). The points a
  // call adds carry its number, 1, 2, ..., in Voxel::stamps; Clear() does not restart it.
  std::uint32_t stamps() const { return stamps_; }

  // The voxel with this key, or nullptr. O(1), no allocation.
  const Voxel* Find(const VoxelKey& key) const;
  // The stored points of the voxel with this key (none if there is no such voxel), read from
  // compact per-slot arrays: a neighbour search touches the bucket, the key and the points,
  // not the voxel's record.
  struct Points {
    const Eigen::Vector3f* offsets = nullptr;  // from the voxel's centre
    int count = 0;
    // Each point's beam direction (EncodeDirection; kUnknownDirection if inserted without an
    // origin), or nullptr without keep_beams.
    const std::uint32_t* beams = nullptr;
  };
  Points FindPoints(const VoxelKey& key) const {
    const std::int32_t slot = SlotOf(key);
    if (slot < 0) return {};
    return {PointsOf(slot), slot_counts_[slot], params_.keep_beams ? BeamsOf(slot) : nullptr};
  }
  const Voxel* FindPoint(const Eigen::Vector3d& p_world) const;
  bool KeyOfPoint(const Eigen::Vector3d& p_world, VoxelKey* key) const {
    return KeyOf(p_world, inv_voxel_size_, key);
  }
  std::size_t BucketIndex(const VoxelKey& key) const {
    // A power-of-two count (the default) takes the low bits: the index of the modulo without
    // its 64-bit division, which took a third of a look-up's time.
    const std::uint64_t h = HashKey(key);
    return static_cast<std::size_t>(bucket_mask_ != 0 ? h & bucket_mask_ : h % buckets_.size());
  }
  // Starts loading the bucket of `key`, so that the Finds of several keys overlap their
  // cache misses instead of waiting for one after another.
  void PrefetchBucket(const VoxelKey& key) const {
    __builtin_prefetch(buckets_.data() + BucketIndex(key));
  }

  std::size_t size() const { return static_cast<std::size_t>(num_used_); }
  std::size_t capacity() const { return static_cast<std::size_t>(params_.capacity); }
  bool empty() const { return num_used_ == 0; }
  const VoxelMapParams& params() const { return params_; }
  // Removes every voxel; keeps the allocated storage.
  void Clear();

  // Visits every voxel in storage order (deterministic for a given history).
  template <typename F>
  void ForEachVoxel(F&& f) const {
    for (int i = 0; i < num_used_; ++i) f(voxels_[i]);
  }
  std::vector<Eigen::Vector3d> AllPoints() const;
  // Bytes a voxel slot costs: its record, its key and count copies, its LRU links and its
  // point storage (offsets, stamps and, with replace_range_ratio, ranges).
  std::size_t BytesPerVoxel() const;
  // Bytes the map holds in memory: the buckets, the slots used so far (a slot stays held
  // after Clear) and the object itself. The slots' arrays are reserved for the capacity but
  // grow with use, so the pages of unused slots are never touched.
  std::size_t MemoryBytes() const;
  // MemoryBytes once every slot of the capacity is in use: what the map can grow to.
  std::size_t ReservedBytes() const;

 private:
  template <typename T>
  using HugeVector = std::vector<T, HugePageAllocator<T>>;
  // The slot of the voxel with this key, or -1 (checked against the compact key copies).
  std::int32_t SlotOf(const VoxelKey& key) const { return SlotIn(BucketIndex(key), key); }
  // As SlotOf, with the key's bucket already known.
  std::int32_t SlotIn(std::size_t bucket, const VoxelKey& key) const {
    const std::int32_t slot = buckets_[bucket];
    return slot >= 0 && slot_keys_[slot] == key ? slot : -1;
  }
  // The point storage of a slot: max_points_per_voxel offsets.
  Eigen::Vector3f* PointsOf(int slot) {
    return point_pool_.data() + static_cast<std::size_t>(slot) * params_.max_points_per_voxel;
  }
  const Eigen::Vector3f* PointsOf(int slot) const {
    return point_pool_.data() + static_cast<std::size_t>(slot) * params_.max_points_per_voxel;
  }
  std::uint32_t* StampsOf(int slot) {
    return stamp_pool_.data() + static_cast<std::size_t>(slot) * params_.max_points_per_voxel;
  }
  std::uint32_t* BeamsOf(int slot) {
    return beam_pool_.data() + static_cast<std::size_t>(slot) * params_.max_points_per_voxel;
  }
  const std::uint32_t* BeamsOf(int slot) const {
    return beam_pool_.data() + static_cast<std::size_t>(slot) * params_.max_points_per_voxel;
  }
  float* RangesOf(int slot) {
    return range_pool_.data() + static_cast<std::size_t>(slot) * params_.max_points_per_voxel;
  }
  bool KeepsRanges() const { return params_.replace_range_ratio > 0.0; }
  // `origin` may be nullptr (unknown); `ranged`: the points keep their ranges and may trade.
  InsertStats InsertFrom(const std::vector<Eigen::Vector3d>& points_world,
                         const Eigen::Vector3d* origin, bool ranged, const VoxelDecider& decide);
  int AcquireSlot(const VoxelKey& key, std::size_t bucket, InsertStats* stats);
  // The next unused slot, its arrays grown to hold it (within their reserved capacity).
  int AddSlot();
  void ResetVoxel(int slot, const VoxelKey& key);
  void AddPoints(int slot, int begin, int end, const std::vector<Eigen::Vector3d>& points,
                 const Eigen::Vector3d* origin, bool ranged, InsertStats* stats);
  // Puts `offset` (measured from `range` along `beam`) in place of the farthest-measured point of a
  // full voxel if replace_range_ratio allows; true if it did.
  bool ReplaceFarthest(int slot, const Eigen::Vector3f& offset, float range, std::uint32_t beam);
  // The mean and scatter of a voxel recomputed from its stored points.
  void RecomputeMoments(Voxel* v) const;
  // True when `offset` lies within min_point_spacing of one of the `count` stored offsets.
  bool Crowded(const Eigen::Vector3f* offsets, int count, const Eigen::Vector3f& offset) const;
  void UpdateShape(Voxel* voxel) const;
  void Unlink(int slot);
  void PushFront(int slot);

  VoxelMapParams params_;
  double inv_voxel_size_;
  float min_spacing2_ = 0.0F;                      // min_point_spacing squared
  HugeVector<Voxel> voxels_;                       // the slots used, `capacity` reserved
  HugeVector<Eigen::Vector3f> point_pool_;         // max_points offsets per slot
  HugeVector<std::uint32_t> stamp_pool_;           // their stamps (a third of their size)
  HugeVector<std::uint32_t> beam_pool_;            // their beam directions (keep_beams)
  HugeVector<float> range_pool_;                   // their ranges (replace_range_ratio > 0)
  HugeVector<std::int32_t> buckets_;               // slot index or -1
  HugeVector<VoxelKey> slot_keys_;                 // voxels_[slot].key
  HugeVector<std::int32_t> slot_counts_;           // voxels_[slot].num_points
  std::uint64_t bucket_mask_ = 0;                  // buckets_.size() - 1 if a power of two
  std::vector<std::int32_t> lru_prev_, lru_next_;  // towards the most / least recent
  std::int32_t lru_head_ = -1;                     // most recently used
  std::int32_t lru_tail_ = -1;                     // least recently used
  std::int32_t num_used_ = 0;
  std::uint64_t insert_calls_ = 0;
  std::uint32_t stamps_ = 0;
  std::vector<std::pair<VoxelKey, std::int32_t>> scratch_;  // (key, point index) of a call
};

}  // namespace ealio::mapping
