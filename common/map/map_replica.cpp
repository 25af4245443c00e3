#include "map/map_replica.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <vector>

#include "map/map_codec.hpp"

namespace swap::map {

std::vector<uint8_t> serializeTree(const octomap::OcTree& tree) { return writeSnapshot(tree, SnapshotFormat::kFull); }

std::unique_ptr<octomap::OcTree> deserializeTree(const std::vector<uint8_t>& bytes) { return readSnapshot(bytes); }

namespace {

void setWhy(std::string* why, const std::string& text) {
  if (why) *why = text;
}

// What OcTree::updateInnerOccupancy() computes, for the nodes above the voxels [begin, end)
// (Morton codes, ascending) only: a full refresh visits the whole tree for every update, which
// cost the planner and meshing most of their CPU at 10 Hz.
void refreshAbove(const octomap::OcTree& tree, octomap::OcTreeNode* node, unsigned depth, const uint64_t* begin,
                  const uint64_t* end) {
  if (depth >= tree.getTreeDepth() || !tree.nodeHasChildren(node)) return;
  const unsigned shift = 3 * (tree.getTreeDepth() - 1 - depth);  // this depth's child index
  for (const uint64_t* it = begin; it != end;) {
    const unsigned child = unsigned(*it >> shift) & 7;
    const uint64_t* next = it;
    while (next != end && (unsigned(*next >> shift) & 7) == child) ++next;
    if (tree.nodeChildExists(node, child)) refreshAbove(tree, tree.getNodeChild(node, child), depth + 1, it, next);
    it = next;
  }
  node->updateOccupancyChildren();
}

}  // namespace

std::string MapReplica::rejectSnapshot(const swap::msgs::mapping::MapSnapshot& snapshot) const {
  const double res = snapshot.resolution();
  if (!(res > 0) || !std::isfinite(res)) return "snapshot resolution must be a finite value > 0";
  const auto& lo = snapshot.bounds_min();
  const auto& hi = snapshot.bounds_max();
  double voxels = 1;
  for (const double extent : {hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z()}) {
    if (!(extent > 0) || !std::isfinite(extent)) return "snapshot bounds are not a box";
    voxels *= std::ceil(extent / res);
  }
  if (voxels > double(limits_.max_voxels))
    return "snapshot bounds hold " + std::to_string(uint64_t(voxels)) + " voxels at " + std::to_string(res) +
           " m, more than the " + std::to_string(limits_.max_voxels) + " a replica takes";
  // The octree addresses 2^16 voxels per axis around the origin.
  const double reach = res * 32768.0;
  for (const double c : {lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()})
    if (std::abs(c) > reach) return "snapshot bounds reach beyond the octree's +-" + std::to_string(reach) + " m";
  return "";
}

MapReplica::Result MapReplica::stale() {
  ++stale_run_;
  return Result::kStale;
}

MapReplica::Result MapReplica::applySnapshot(const swap::msgs::mapping::MapSnapshot& snapshot, std::string* why) {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  const bool resync = stale_run_ >= kStaleRunToResync;
  if (tree_ && !resync && epochOf(snapshot.seq()) == epochOf(seq_) && snapshot.seq() <= seq_) return stale();
  if (const auto reason = rejectSnapshot(snapshot); !reason.empty()) {
    setWhy(why, reason);
    return Result::kRejected;
  }
  std::unique_ptr<octomap::OcTree> tree;
  try {
    tree = readSnapshot(snapshot.octree().data(), snapshot.octree().size(), SnapshotFormat::kFull);
  } catch (const std::exception& e) {
    setWhy(why, e.what());
    return Result::kRejected;
  }
  if (std::abs(tree->getResolution() - snapshot.resolution()) > 1e-9) {
    setWhy(why, "snapshot octree resolution differs from the message's");
    return Result::kRejected;
  }
  tree_ = std::move(tree);
  seq_ = snapshot.seq();
  stale_run_ = 0;
  const auto& lo = snapshot.bounds_min();
  const auto& hi = snapshot.bounds_max();
  bounds_ = {core::Vec3(lo.x(), lo.y(), lo.z()), core::Vec3(hi.x(), hi.y(), hi.z())};
  stats_ = snapshot.stats();
  drainBuffered({});  // a snapshot's readers rebuild from the tree, which holds these too
  return Result::kApplied;
}

MapReplica::Result MapReplica::applyUpdate(const swap::msgs::mapping::MapUpdate& update, std::string* why,
                                           const VoxelSink& sink) {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  if (update.keys().size() != update.log_odds().size()) {
    setWhy(why, "update has " + std::to_string(update.keys().size()) + " keys but " +
                    std::to_string(update.log_odds().size()) + " values");
    return Result::kRejected;
  }
  for (const float v : update.log_odds()) {
    if (!std::isfinite(v)) {
      setWhy(why, "update carries a non-finite log-odds value");
      return Result::kRejected;
    }
  }
  const bool same_epoch = tree_ && epochOf(update.seq()) == epochOf(seq_);
  if (same_epoch && update.seq() <= seq_) return stale();
  if (tree_ && update.seq() == seq_ + 1 && std::abs(update.resolution() - tree_->getResolution()) > 1e-9) {
    setWhy(why, "update resolution differs from the map's");
    return Result::kRejected;
  }
  if (!tree_ || update.seq() != seq_ + 1) {
    // Held until the gap closes or a snapshot of its epoch arrives; the oldest go first.
    const std::size_t bytes = update.keys().size() * (sizeof(uint64_t) + sizeof(float));
    if (bytes > limits_.max_buffered_bytes) {
      setWhy(why, "update of " + std::to_string(update.keys().size()) + " voxels is larger than the replica's buffer");
      return Result::kRejected;
    }
    if (auto old = buffered_.find(update.seq()); old != buffered_.end()) {
      buffered_bytes_ -= old->second.keys().size() * (sizeof(uint64_t) + sizeof(float));
      buffered_.erase(old);
    }
    while (!buffered_.empty() && buffered_bytes_ + bytes > limits_.max_buffered_bytes) {
      buffered_bytes_ -= buffered_.begin()->second.keys().size() * (sizeof(uint64_t) + sizeof(float));
      buffered_.erase(buffered_.begin());
    }
    buffered_[update.seq()] = update;
    buffered_bytes_ += bytes;
    return Result::kBuffered;
  }
  stale_run_ = 0;
  applyVoxels(update, sink);
  drainBuffered(sink);
  return Result::kApplied;
}

void MapReplica::applyVoxels(const swap::msgs::mapping::MapUpdate& update, const VoxelSink& sink) {
  const auto& keys = update.keys();
  const auto& values = update.log_odds();
  const float threshold = tree_->getOccupancyThresLog();
  std::vector<uint64_t> codes(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    const octomap::OcTreeKey key = unpackKey(keys[i]);
    // lazy_eval: inner nodes are refreshed once after the batch.
    tree_->setNodeValue(key, values[i], true);
    if (sink) sink(key, values[i], values[i] >= threshold);
    codes[i] = morton::encode(key);
  }
  if (!std::is_sorted(codes.begin(), codes.end())) std::sort(codes.begin(), codes.end());  // mapping's are
  if (tree_->getRoot() && !codes.empty())
    refreshAbove(*tree_, tree_->getRoot(), 0, codes.data(), codes.data() + codes.size());
  seq_ = update.seq();
  stats_ = update.stats();
}

void MapReplica::drainBuffered(const VoxelSink& sink) {
  // Updates of the map's epoch are applied in sequence up to the first gap; those of other
  // epochs wait for a snapshot of theirs.
  for (auto it = buffered_.begin(); it != buffered_.end();) {
    if (epochOf(it->first) != epochOf(seq_)) {
      ++it;
      continue;
    }
    if (it->first > seq_ + 1) break;
    if (it->first == seq_ + 1 && std::abs(it->second.resolution() - tree_->getResolution()) <= 1e-9)
      applyVoxels(it->second, sink);
    buffered_bytes_ -= it->second.keys().size() * (sizeof(uint64_t) + sizeof(float));
    it = buffered_.erase(it);
  }
}

bool MapReplica::ready() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return tree_ != nullptr;
}

uint64_t MapReplica::seq() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return seq_;
}

double MapReplica::resolution() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return tree_ ? tree_->getResolution() : 0.0;
}

core::Aabb MapReplica::bounds() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return bounds_;
}

swap::msgs::mapping::MapStats MapReplica::stats() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return stats_;
}

VoxelClass MapReplica::state(const core::Vec3& p) const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  if (!tree_) return VoxelClass::kUnknown;
  octomap::OcTreeKey key;
  if (!tree_->coordToKeyChecked(p.x(), p.y(), p.z(), key)) return VoxelClass::kUnknown;
  return classAt(*tree_, key);
}

std::optional<core::Vec3> MapReplica::castRay(const core::Vec3& origin, const core::Vec3& direction, double range,
                                              bool* stopped_at_unknown) const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  if (stopped_at_unknown) *stopped_at_unknown = false;
  if (!tree_ || !origin.allFinite() || !direction.allFinite() || direction.norm() < 1e-9 || !(range > 0))
    return std::nullopt;
  // Bounded: OctoMap's castRay is undefined on non-finite input and unbounded on range <= 0.
  const core::Vec3 d = direction.normalized();
  octomap::point3d end;
  const bool hit = tree_->castRay(octomap::point3d(origin.x(), origin.y(), origin.z()),
                                  octomap::point3d(d.x(), d.y(), d.z()), end, /*ignoreUnknownCells=*/false, range);
  if (hit) return core::Vec3(end.x(), end.y(), end.z());
  if (stopped_at_unknown) {
    octomap::OcTreeKey key;
    *stopped_at_unknown = tree_->coordToKeyChecked(end, key) && !tree_->search(key) &&
                          (core::Vec3(end.x(), end.y(), end.z()) - origin).norm() < range - tree_->getResolution();
  }
  return std::nullopt;
}

MapReplica::BoxCounts MapReplica::countInBox(const core::Aabb& box) const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  BoxCounts counts;
  if (!tree_ || !box.valid()) return counts;
  const double r = tree_->getResolution();
  for (double z = box.min.z() + r / 2; z < box.max.z(); z += r)
    for (double y = box.min.y() + r / 2; y < box.max.y(); y += r)
      for (double x = box.min.x() + r / 2; x < box.max.x(); x += r) {
        octomap::OcTreeKey key;
        const auto state = tree_->coordToKeyChecked(x, y, z, key) ? classAt(*tree_, key) : VoxelClass::kUnknown;
        ++(state == VoxelClass::kFree ? counts.free : state == VoxelClass::kOccupied ? counts.occupied : counts.unknown);
      }
  return counts;
}

void MapReplica::read(const std::function<void(const octomap::OcTree&)>& f) const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  if (!tree_) throw std::logic_error("MapReplica::read before the first snapshot");
  f(*tree_);
}

std::shared_ptr<const octomap::OcTree> MapReplica::lockedTree() const {
  auto lock = std::make_shared<std::shared_lock<std::shared_mutex>>(mutex_);
  if (!tree_) return nullptr;
  // Aliasing: shares ownership of the lock, points at the tree.
  return std::shared_ptr<const octomap::OcTree>(lock, tree_.get());
}

}  // namespace swap::map
