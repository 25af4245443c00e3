#include "planner/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swap::planner {

namespace {

// OctoMap's key of coordinate c: floor(c / res) + 2^15.
constexpr int kKeyOffset = 32768;

int keyOf(double c, double res) { return static_cast<int>(std::floor(c / res)) + kKeyOffset; }

}  // namespace

OccupancyGrid::OccupancyGrid(const core::Aabb& bounds, double resolution) : bounds_(bounds), resolution_(resolution) {
  if (!bounds.valid()) throw std::invalid_argument("OccupancyGrid: bounds must have max > min on every axis");
  if (!(resolution > 0)) throw std::invalid_argument("OccupancyGrid: resolution must be > 0");
  const int kx0 = keyOf(bounds.min.x(), resolution), ky0 = keyOf(bounds.min.y(), resolution),
            kz0 = keyOf(bounds.min.z(), resolution);
  // Cells whose lower corner lies below max: the grid covers [min, max) rounded out to cells.
  const double eps = 1e-6 * resolution;
  const int kx1 = keyOf(bounds.max.x() - eps, resolution), ky1 = keyOf(bounds.max.y() - eps, resolution),
            kz1 = keyOf(bounds.max.z() - eps, resolution);
  nx_ = kx1 - kx0 + 1;
  ny_ = ky1 - ky0 + 1;
  nz_ = kz1 - kz0 + 1;
  const double cells = double(nx_) * ny_ * nz_;
  if (cells > 2e9) throw std::invalid_argument("OccupancyGrid: bounds / resolution give more than 2e9 cells");
  origin_key_ = octomap::OcTreeKey(static_cast<uint16_t>(kx0), static_cast<uint16_t>(ky0), static_cast<uint16_t>(kz0));
  origin_ = core::Vec3(kx0 - kKeyOffset, ky0 - kKeyOffset, kz0 - kKeyOffset) * resolution;
  cells_.assign(static_cast<size_t>(cells), 0);
}

Index OccupancyGrid::indexOf(const core::Vec3& p) const {
  // Clamped before the cast: a far-away or non-finite point (a hostile request, say) gives an
  // index far outside the grid, never the undefined result of casting a huge double to int.
  const auto cell = [this](double v, double o) {
    const double i = std::floor((v - o) / resolution_);
    return std::isfinite(i) ? static_cast<int>(std::clamp(i, -1e8, 1e8)) : -100'000'000;
  };
  return {cell(p.x(), origin_.x()), cell(p.y(), origin_.y()), cell(p.z(), origin_.z())};
}

core::Vec3 OccupancyGrid::centre(const Index& i) const {
  return origin_ + (core::Vec3(i.x, i.y, i.z) + core::Vec3::Constant(0.5)) * resolution_;
}

void OccupancyGrid::assign(const octomap::OcTree& tree) {
  if (std::abs(tree.getResolution() - resolution_) > 1e-9)
    throw std::invalid_argument("OccupancyGrid::assign: tree resolution differs from the grid's");
  for (auto& v : cells_) v &= kSeenBit;  // keep camera marks, forget occupancy
  const octomap::point3d lo(static_cast<float>(bounds_.min.x()), static_cast<float>(bounds_.min.y()),
                            static_cast<float>(bounds_.min.z()));
  const octomap::point3d hi(static_cast<float>(bounds_.max.x()), static_cast<float>(bounds_.max.y()),
                            static_cast<float>(bounds_.max.z()));
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    const Cell c = tree.isNodeOccupied(*it) ? Cell::kOccupied : Cell::kFree;
    // A pruned leaf at depth d covers 2^(max_depth - d) finest cells per axis.
    const int span = 1 << (max_depth - it.getDepth());
    const auto k = it.getIndexKey();
    const int x0 = std::max(0, k[0] - origin_key_[0]), x1 = std::min(nx_, k[0] - origin_key_[0] + span);
    const int y0 = std::max(0, k[1] - origin_key_[1]), y1 = std::min(ny_, k[1] - origin_key_[1] + span);
    const int z0 = std::max(0, k[2] - origin_key_[2]), z1 = std::min(nz_, k[2] - origin_key_[2] + span);
    for (int z = z0; z < z1; ++z)
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) setCell({x, y, z}, c);
  }
}

void OccupancyGrid::set(const octomap::OcTreeKey& key, Cell c) {
  const Index i{key[0] - origin_key_[0], key[1] - origin_key_[1], key[2] - origin_key_[2]};
  if (inside(i)) setCell(i, c);
}

uint64_t OccupancyGrid::count(Cell c) const {
  uint64_t n = 0;
  for (const auto v : cells_) n += static_cast<Cell>(v & 3) == c;
  return n;
}

}  // namespace swap::planner
