#include "mapping/voxel_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mapping/covariance.h"
#include "mapping/direction_code.h"
#include "mapping/mapping_error.h"

namespace ealio::mapping {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw MappingError("VoxelMapParams: " + what);
}

void Validate(const VoxelMapParams& p) {
  Require(std::isfinite(p.voxel_size) && p.voxel_size > 0.0,
          "voxel_size must be positive and finite, got " + std::to_string(p.voxel_size));
  Require(p.capacity >= 1, "capacity must be >= 1, got " + std::to_string(p.capacity));
  Require(p.num_buckets >= 1, "num_buckets must be >= 1, got " + std::to_string(p.num_buckets));
  Require(p.max_points_per_voxel >= 1,
          "max_points_per_voxel must be >= 1, got " + std::to_string(p.max_points_per_voxel));
  Require(static_cast<long long>(p.capacity) * p.max_points_per_voxel <=
              std::numeric_limits<std::int32_t>::max(),
          "capacity * max_points_per_voxel exceeds 2^31 points");
  Require(std::isfinite(p.replace_range_ratio) &&
              (p.replace_range_ratio == 0.0 || p.replace_range_ratio >= 1.0),
          "replace_range_ratio must be 0 (off) or at least 1, got " +
              std::to_string(p.replace_range_ratio));
  Require(p.min_points_for_covariance >= 3 && p.min_points_for_covariance <= p.max_points_per_voxel,
          "min_points_for_covariance must be in [3, max_points_per_voxel], got " +
              std::to_string(p.min_points_for_covariance));
  Require(std::isfinite(p.min_point_spacing) && p.min_point_spacing >= 0.0,
          "min_point_spacing must be >= 0 and finite");
  Require(p.plane_eigenvalues.allFinite() && p.plane_eigenvalues.minCoeff() > 0.0,
          "plane_eigenvalues must be positive and finite");
}

}  // namespace

VoxelMap::VoxelMap(const VoxelMapParams& params) : params_(params) {
  Validate(params_);
  inv_voxel_size_ = 1.0 / params_.voxel_size;
  min_spacing2_ = static_cast<float>(params_.min_point_spacing * params_.min_point_spacing);
  // The slots' arrays are reserved for the whole capacity, so they never move (a Voxel's
  // offsets and stamps point into them), but they grow with the slots in use: the pages of
  // slots never used are never touched, and the memory a run holds is what its map needs.
  const std::size_t capacity = static_cast<std::size_t>(params_.capacity);
  voxels_.reserve(capacity);
  point_pool_.reserve(capacity * params_.max_points_per_voxel);
  stamp_pool_.reserve(capacity * params_.max_points_per_voxel);
  if (params_.keep_beams) beam_pool_.reserve(capacity * params_.max_points_per_voxel);
  if (KeepsRanges()) range_pool_.reserve(capacity * params_.max_points_per_voxel);
  slot_keys_.reserve(capacity);
  slot_counts_.reserve(capacity);
  lru_prev_.reserve(capacity);
  lru_next_.reserve(capacity);
  buckets_.assign(params_.num_buckets, -1);
  const auto n = static_cast<std::uint64_t>(params_.num_buckets);
  if ((n & (n - 1)) == 0) bucket_mask_ = n - 1;
}

int VoxelMap::AddSlot() {
  const int slot = num_used_++;
  if (static_cast<std::size_t>(slot) < voxels_.size()) return slot;  // grown before a Clear
  const std::size_t points = voxels_.size() + 1;
  voxels_.emplace_back();
  point_pool_.resize(points * params_.max_points_per_voxel);
  stamp_pool_.resize(points * params_.max_points_per_voxel);
  if (params_.keep_beams) beam_pool_.resize(points * params_.max_points_per_voxel);
  if (KeepsRanges()) range_pool_.resize(points * params_.max_points_per_voxel);
  slot_keys_.emplace_back();
  slot_counts_.push_back(0);
  lru_prev_.push_back(-1);
  lru_next_.push_back(-1);
  Voxel& v = voxels_[slot];
  v.offsets = PointsOf(slot);
  v.stamps = StampsOf(slot);
  v.max_points = params_.max_points_per_voxel;
  return slot;
}

void VoxelMap::Clear() {
  std::fill(buckets_.begin(), buckets_.end(), -1);
  std::fill(lru_prev_.begin(), lru_prev_.end(), -1);
  std::fill(lru_next_.begin(), lru_next_.end(), -1);
  lru_head_ = lru_tail_ = -1;
  num_used_ = 0;
}

const Voxel* VoxelMap::Find(const VoxelKey& key) const {
  const std::int32_t slot = SlotOf(key);
  return slot < 0 ? nullptr : &voxels_[slot];
}

const Voxel* VoxelMap::FindPoint(const Eigen::Vector3d& p_world) const {
  VoxelKey key;
  return KeyOfPoint(p_world, &key) ? Find(key) : nullptr;
}

InsertStats VoxelMap::Insert(const std::vector<Eigen::Vector3d>& points_world) {
  return Insert(points_world, [](const Voxel* existing) {
    return VoxelDecision{VoxelDecision::Action::kInsert, existing ? existing->confidence : 1.0};
  });
}

InsertStats VoxelMap::Insert(const std::vector<Eigen::Vector3d>& points_world,
                             const VoxelDecider& decide) {
  return InsertFrom(points_world, nullptr, /*ranged=*/false, decide);
}

InsertStats VoxelMap::Insert(const std::vector<Eigen::Vector3d>& points_world,
                             const Eigen::Vector3d& origin, RangeTrade trade) {
  return Insert(
      points_world, origin,
      [](const Voxel* existing) {
        return VoxelDecision{VoxelDecision::Action::kInsert, existing ? existing->confidence : 1.0};
      },
      trade);
}

InsertStats VoxelMap::Insert(const std::vector<Eigen::Vector3d>& points_world,
                             const Eigen::Vector3d& origin, const VoxelDecider& decide,
                             RangeTrade trade) {
  if (!origin.allFinite()) throw MappingError("VoxelMap::Insert: the origin is not finite");
  return InsertFrom(points_world, &origin, KeepsRanges() && trade == RangeTrade::kAllowed, decide);
}

InsertStats VoxelMap::InsertFrom(const std::vector<Eigen::Vector3d>& points_world,
                                 const Eigen::Vector3d* origin, bool ranged,
                                 const VoxelDecider& decide) {
  if (!decide) throw MappingError("VoxelMap::Insert: the decider is empty");
  ++insert_calls_;
  InsertStats stats;
  scratch_.clear();
  for (std::size_t i = 0; i < points_world.size(); ++i) {
    VoxelKey key;
    if (KeyOfPoint(points_world[i], &key)) {
      scratch_.emplace_back(key, static_cast<std::int32_t>(i));
    } else {
      ++stats.points_rejected;
    }
  }
  // Grouping by key makes the decider's "once per voxel" hold by construction, and the sort
  // (by key, then by point index) makes the outcome independent of hash-table iteration.
  std::sort(scratch_.begin(), scratch_.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second < b.second;
  });
  const int n = static_cast<int>(scratch_.size());
  if (n > 0) ++stamps_;
  constexpr int kPrefetchAhead = 32;  // points: a few voxels ahead
  for (int begin = 0, end = 0; begin < n; begin = end) {
    if (begin + kPrefetchAhead < n) PrefetchBucket(scratch_[begin + kPrefetchAhead].first);
    const VoxelKey key = scratch_[begin].first;
    for (end = begin + 1; end < n && scratch_[end].first == key;) ++end;
    const std::size_t bucket = BucketIndex(key);
    int slot = SlotIn(bucket, key);
    const bool exists = slot >= 0;
    const VoxelDecision decision = decide(exists ? &voxels_[slot] : nullptr);
    if (decision.action == VoxelDecision::Action::kRefuse) {
      ++stats.refused;
      continue;
    }
    if (!std::isfinite(decision.confidence)) {
      throw MappingError("VoxelMap::Insert: the decider returned a non-finite confidence");
    }
    if (exists) {
      ++stats.updated;
      Unlink(slot);
    } else {
      slot = AcquireSlot(key, bucket, &stats);
    }
    AddPoints(slot, begin, end, points_world, origin, ranged, &stats);
    voxels_[slot].confidence = decision.confidence;
    voxels_[slot].last_used = insert_calls_;
    PushFront(slot);
  }
  return stats;
}

// A storage slot for a new voxel `key` whose home is `bucket`, unlinked from the LRU list and
// reset; applies the collision and eviction rules of the header.
int VoxelMap::AcquireSlot(const VoxelKey& key, std::size_t bucket, InsertStats* stats) {
  std::int32_t slot = buckets_[bucket];
  if (slot >= 0) {  // hash collision: the old voxel is removed and replaced (Sec. III-C, 1)
    ++stats->replaced;
    Unlink(slot);
  } else if (num_used_ < params_.capacity) {
    ++stats->created;
    slot = AddSlot();
  } else {  // full: evict the least recently used voxel
    ++stats->created;
    ++stats->evicted;
    slot = lru_tail_;
    Unlink(slot);
    buckets_[BucketIndex(voxels_[slot].key)] = -1;
  }
  buckets_[bucket] = slot;
  ResetVoxel(slot, key);
  return slot;
}

void VoxelMap::ResetVoxel(int slot, const VoxelKey& key) {
  Voxel& v = voxels_[slot];
  v.key = key;
  v.center = VoxelCenter(key, params_.voxel_size);
  v.num_points = 0;
  slot_keys_[slot] = key;
  slot_counts_[slot] = 0;
  v.mean.setZero();
  v.scatter.setZero();
  v.has_covariance = false;
  v.regularized_covariance.setIdentity();
  v.normal = Eigen::Vector3d::UnitZ();
  v.planarity = 0.0;
  v.confidence = 1.0;
}

void VoxelMap::AddPoints(int slot, int begin, int end, const std::vector<Eigen::Vector3d>& points,
                         const Eigen::Vector3d* origin, bool ranged, InsertStats* stats) {
  Voxel& v = voxels_[slot];
  Eigen::Vector3f* offsets = PointsOf(slot);
  std::uint32_t* stamps = StampsOf(slot);
  // Without a range (no origin, or the call may not trade) a point is never replaced and never
  // replaces.
  const int before = v.num_points;
  int replaced = 0;
  for (int j = begin; j < end; ++j) {
    const Eigen::Vector3d& p = points[scratch_[j].second];
    if (v.full() && !ranged) {
      stats->points_capped += end - j;
      break;
    }
    const Eigen::Vector3f offset = (p - v.center).cast<float>();
    if (Crowded(offsets, v.num_points, offset)) {
      ++stats->points_crowded;
      continue;
    }
    const float range =
        ranged ? static_cast<float>((p - *origin).norm()) : std::numeric_limits<float>::infinity();
    const std::uint32_t beam =
        params_.keep_beams && origin != nullptr ? EncodeDirection(p - *origin) : kUnknownDirection;
    if (v.full()) {
      if (ReplaceFarthest(slot, offset, range, beam)) {
        ++replaced;
      } else {
        ++stats->points_capped;
      }
      continue;
    }
    offsets[v.num_points] = offset;
    stamps[v.num_points] = stamps_;
    if (params_.keep_beams) BeamsOf(slot)[v.num_points] = beam;
    if (KeepsRanges()) RangesOf(slot)[v.num_points] = range;
    // Welford: the scatter update uses the deviations before and after the mean moves.
    ++v.num_points;
    const Eigen::Vector3d delta = p - v.mean;
    v.mean += delta / v.num_points;
    v.scatter += delta * (p - v.mean).transpose();
  }
  // Replacing moves points inside the voxel: the running moments no longer hold.
  if (replaced > 0) RecomputeMoments(&v);
  stats->points_added += v.num_points - before;
  stats->points_replacing += replaced;
  slot_counts_[slot] = v.num_points;
  if ((replaced > 0 || v.num_points != before) &&
      v.num_points >= params_.min_points_for_covariance) {
    UpdateShape(&v);
  }
}

bool VoxelMap::ReplaceFarthest(int slot, const Eigen::Vector3f& offset, float range,
                               std::uint32_t beam) {
  const Voxel& v = voxels_[slot];
  float* ranges = RangesOf(slot);
  std::uint32_t* stamps = StampsOf(slot);
  int farthest = -1;
  for (int i = 0; i < v.num_points; ++i) {
    // A point this call added is as new as the candidate, and one of unknown range (inserted
    // without an origin) cannot be compared: both stay.
    if (stamps[i] == stamps_ || !std::isfinite(ranges[i])) continue;
    if (farthest < 0 || ranges[i] > ranges[farthest]) farthest = i;
  }
  const double ratio = params_.replace_range_ratio;
  if (farthest < 0 || !(static_cast<double>(range) * ratio <= ranges[farthest])) return false;
  PointsOf(slot)[farthest] = offset;
  stamps[farthest] = stamps_;
  ranges[farthest] = range;
  if (params_.keep_beams) BeamsOf(slot)[farthest] = beam;
  return true;
}

void VoxelMap::RecomputeMoments(Voxel* v) const {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < v->num_points; ++i) mean += v->offsets[i].cast<double>();
  mean /= v->num_points;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i = 0; i < v->num_points; ++i) {
    const Eigen::Vector3d d = v->offsets[i].cast<double>() - mean;
    scatter += d * d.transpose();
  }
  v->mean = v->center + mean;
  v->scatter = scatter;
}

bool VoxelMap::Crowded(const Eigen::Vector3f* offsets, int count,
                       const Eigen::Vector3f& offset) const {
  if (min_spacing2_ <= 0.0F) return false;
  for (int i = 0; i < count; ++i) {
    if ((offsets[i] - offset).squaredNorm() < min_spacing2_) return true;
  }
  return false;
}

void VoxelMap::UpdateShape(Voxel* v) const {
  const SurfaceShape shape = AnalyzeCovariance(v->Covariance(), /*fast=*/true);
  v->has_covariance = true;
  v->normal = shape.normal;
  v->planarity = shape.planarity;
  v->regularized_covariance = RegularizeCovariance(shape, params_.plane_eigenvalues);
}

void VoxelMap::Unlink(int slot) {
  const std::int32_t prev = lru_prev_[slot];
  const std::int32_t next = lru_next_[slot];
  (prev >= 0 ? lru_next_[prev] : lru_head_) = next;
  (next >= 0 ? lru_prev_[next] : lru_tail_) = prev;
  lru_prev_[slot] = lru_next_[slot] = -1;
}

void VoxelMap::PushFront(int slot) {
  lru_prev_[slot] = -1;
  lru_next_[slot] = lru_head_;
  if (lru_head_ >= 0) lru_prev_[lru_head_] = slot;
  lru_head_ = slot;
  if (lru_tail_ < 0) lru_tail_ = slot;
}

std::vector<Eigen::Vector3d> VoxelMap::AllPoints() const {
  std::vector<Eigen::Vector3d> out;
  ForEachVoxel([&out](const Voxel& v) {
    for (int i = 0; i < v.num_points; ++i) out.push_back(v.Point(i));
  });
  return out;
}

std::size_t VoxelMap::BytesPerVoxel() const {
  return sizeof(Voxel) + sizeof(VoxelKey) + 3 * sizeof(std::int32_t) +
         static_cast<std::size_t>(params_.max_points_per_voxel) *
             (sizeof(Eigen::Vector3f) + sizeof(std::uint32_t) +
              (params_.keep_beams ? sizeof(std::uint32_t) : 0) +
              (KeepsRanges() ? sizeof(float) : 0));
}

std::size_t VoxelMap::MemoryBytes() const {
  return sizeof(*this) + buckets_.capacity() * sizeof(std::int32_t) +
         scratch_.capacity() * sizeof(scratch_[0]) + voxels_.size() * BytesPerVoxel();
}

std::size_t VoxelMap::ReservedBytes() const {
  return MemoryBytes() + (capacity() - voxels_.size()) * BytesPerVoxel();
}

}  // namespace ealio::mapping
