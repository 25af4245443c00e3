#include "planner/collision.hpp"

#include <fcl/geometry/octree/octree.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/params.hpp"

namespace swap::planner {

void CollisionParams::validate() const {
  core::ParamCheck check;
  for (int a = 0; a < 3; ++a) check.range("robot.size", robot_size[a], {0.01, 10});
  check.range("robot.margin", margin, {0, 2})
      .range("collision.step", step, {0.01, 1})
      .range("collision.clear_radius", clear_radius, {0, 5})
      .done();
}

CollisionChecker::CollisionChecker(const OccupancyGrid& grid, const CollisionParams& params)
    : grid_(grid), params_(params) {
  params.validate();
  // Yaw-independent footprint: the half diagonal in xy of the box grown by the margin, so it
  // contains the grown box at every yaw (the exact FCL check uses that box, yawed).
  const double half_xy = 0.5 * std::hypot(params.robot_size.x() + 2 * params.margin,
                                          params.robot_size.y() + 2 * params.margin);
  half_ = core::Vec3(half_xy, half_xy, 0.5 * params.robot_size.z() + params.margin);
  const double r = grid.resolution();
  // A cell is hit when the box reaches into it: |cell centre - p| < half + r/2 per axis; with p
  // anywhere in its own cell, ceil(half / r) neighbouring cells on each side cover every case.
  radius_ = {static_cast<int>(std::ceil(half_.x() / r)), static_cast<int>(std::ceil(half_.y() / r)),
             static_cast<int>(std::ceil(half_.z() / r))};
}

bool CollisionChecker::blockedCell(const Index& i) const {
  if (!grid_.inside(i)) return true;  // leaving the exploration bounds counts as a collision
  const Cell c = grid_.at(i);
  if (c == Cell::kFree) return false;
  if (c == Cell::kOccupied) return true;
  return (grid_.centre(i) - robot_).norm() > params_.clear_radius;
}

void CollisionChecker::prepare(const core::Aabb& region, const core::Vec3& robot) {
  robot_ = robot;
  const Index lo = grid_.indexOf(region.min), hi = grid_.indexOf(region.max);
  region_lo_ = {std::max(0, lo.x), std::max(0, lo.y), std::max(0, lo.z)};
  const Index top{std::min(grid_.sizeX() - 1, hi.x), std::min(grid_.sizeY() - 1, hi.y),
                  std::min(grid_.sizeZ() - 1, hi.z)};
  region_size_ = {std::max(0, top.x - region_lo_.x + 1), std::max(0, top.y - region_lo_.y + 1),
                  std::max(0, top.z - region_lo_.z + 1)};
  const size_t nx = region_size_.x, ny = region_size_.y, nz = region_size_.z;
  // Blocked cells over the region grown by the inflation radius, then a separable max filter
  // (x, then y, then z): mask(c) = any blocked cell within the radius box around c.
  const int gx = region_size_.x + 2 * radius_.x, gy = region_size_.y + 2 * radius_.y,
            gz = region_size_.z + 2 * radius_.z;
  std::vector<uint8_t> a(static_cast<size_t>(gx) * gy * gz);
  auto at = [&](std::vector<uint8_t>& v, int x, int y, int z) -> uint8_t& {
    return v[(static_cast<size_t>(z) * gy + y) * gx + x];
  };
  for (int z = 0; z < gz; ++z)
    for (int y = 0; y < gy; ++y)
      for (int x = 0; x < gx; ++x)
        at(a, x, y, z) = blockedCell({region_lo_.x - radius_.x + x, region_lo_.y - radius_.y + y,
                                      region_lo_.z - radius_.z + z});
  std::vector<uint8_t> b(a.size(), 0);
  auto dilate = [&](std::vector<uint8_t>& src, std::vector<uint8_t>& dst, int axis, int rad) {
    for (int z = 0; z < gz; ++z)
      for (int y = 0; y < gy; ++y)
        for (int x = 0; x < gx; ++x) {
          uint8_t v = 0;
          for (int d = -rad; d <= rad && !v; ++d) {
            int xx = x, yy = y, zz = z;
            (axis == 0 ? xx : axis == 1 ? yy : zz) += d;
            if (xx < 0 || yy < 0 || zz < 0 || xx >= gx || yy >= gy || zz >= gz) continue;
            v = at(src, xx, yy, zz);
          }
          at(dst, x, y, z) = v;
        }
  };
  dilate(a, b, 0, radius_.x);
  dilate(b, a, 1, radius_.y);
  dilate(a, b, 2, radius_.z);
  robot_blocked_ = false;
  mask_.assign(nx * ny * nz, 0);
  for (size_t z = 0; z < nz; ++z)
    for (size_t y = 0; y < ny; ++y)
      for (size_t x = 0; x < nx; ++x)
        mask_[(z * ny + y) * nx + x] = at(b, static_cast<int>(x) + radius_.x, static_cast<int>(y) + radius_.y,
                                          static_cast<int>(z) + radius_.z);
  escape_radius_ = params_.margin + grid_.resolution();
  robot_blocked_ = !pointFree(robot);
}

bool CollisionChecker::pointFreeDirect(const core::Vec3& p) const {
  const Index lo = grid_.indexOf(p - half_), hi = grid_.indexOf(p + half_);
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x)
        if (blockedCell({x, y, z})) return false;
  return true;
}

bool CollisionChecker::pointFree(const core::Vec3& p) const {
  if (!p.allFinite()) return false;
  const Index i = grid_.indexOf(p);
  const int x = i.x - region_lo_.x, y = i.y - region_lo_.y, z = i.z - region_lo_.z;
  if (x >= 0 && y >= 0 && z >= 0 && x < region_size_.x && y < region_size_.y && z < region_size_.z) {
    // The mask is per cell (robot anywhere in it); the exact box overlap is then refined only
    // where the mask says blocked, so the mask never makes a free pose look blocked wrongly
    // near the boundary of a cell.
    if (!mask_[(static_cast<size_t>(z) * region_size_.y + y) * region_size_.x + x]) return true;
  }
  return pointFreeDirect(p);
}

bool CollisionChecker::startAllowed(const core::Vec3& p) const { return pointFree(p) || isBlockedRobot(p); }

bool CollisionChecker::segmentFree(const core::Vec3& a, const core::Vec3& b) const {
  return !firstBlocked(a, b).has_value();
}

std::optional<CollisionChecker::Blocked> CollisionChecker::firstBlocked(const core::Vec3& a,
                                                                        const core::Vec3& b) const {
  // A segment longer than any map (or not finite) is not free; this also keeps the step count an int.
  const double samples = std::ceil((b - a).norm() / params_.step);
  if (!(samples <= 1e7)) return Blocked{};
  const int steps = std::max(1, static_cast<int>(samples));
  const bool from_robot = isBlockedRobot(a), to_robot = isBlockedRobot(b);
  double last_free = 0.0;
  for (int s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    const core::Vec3 p = a + (b - a) * t;
    if (from_robot && (p - a).norm() <= escape_radius_) continue;
    if (to_robot && (p - b).norm() <= escape_radius_) continue;
    if (!pointFree(p)) return Blocked{t, last_free};
    last_free = t;
  }
  return std::nullopt;
}

bool CollisionChecker::pathFree(const std::vector<core::Vec3>& path) const {
  for (size_t i = 0; i + 1 < path.size(); ++i)
    if (!segmentFree(path[i], path[i + 1])) return false;
  return path.size() != 1 || pointFree(path.front());
}

struct FclValidator::Impl {
  std::shared_ptr<fcl::OcTree<double>> octree;
  std::shared_ptr<fcl::Box<double>> box;
  double escape_radius = 0.0;
};

FclValidator::FclValidator(std::shared_ptr<const octomap::OcTree> tree, const core::Vec3& robot_size, double margin)
    : impl_(std::make_unique<Impl>()) {
  if (!tree) throw std::invalid_argument("FclValidator needs a tree");
  impl_->octree = std::make_shared<fcl::OcTree<double>>(tree);
  impl_->box = std::make_shared<fcl::Box<double>>(robot_size.x() + 2 * margin, robot_size.y() + 2 * margin,
                                                   robot_size.z() + 2 * margin);
  impl_->escape_radius = margin + tree->getResolution();  // as CollisionChecker's
}

FclValidator::~FclValidator() = default;

bool FclValidator::boxFree(const core::Vec3& p, double yaw) const {
  fcl::CollisionObject<double> map(impl_->octree, fcl::Transform3d::Identity());
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = p;
  pose.linear() = Eigen::AngleAxisd(yaw, core::Vec3::UnitZ()).toRotationMatrix();
  fcl::CollisionObject<double> robot(impl_->box, pose);
  fcl::CollisionRequest<double> request;
  fcl::CollisionResult<double> result;
  fcl::collide(&robot, &map, request, result);
  return !result.isCollision();
}

bool FclValidator::pathFree(const std::vector<core::Vec3>& path, double step) const {
  return !firstCollision(path, step).has_value();
}

std::optional<core::Vec3> FclValidator::firstCollision(const std::vector<core::Vec3>& path, double step) const {
  if (path.size() < 2) return std::nullopt;
  // A robot whose box already touches the map (voxels added around it while it hovered close to
  // a surface) may leave: poses within the escape radius of the start are not checked then.
  const core::Vec3 first = path[1] - path[0];
  const bool escaping = !boxFree(path[0], std::atan2(first.y(), first.x()));
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const core::Vec3 d = path[i + 1] - path[i];
    const double yaw = std::atan2(d.y(), d.x());
    const int steps = std::max(1, static_cast<int>(std::ceil(d.norm() / step)));
    for (int s = 0; s <= steps; ++s) {
      const core::Vec3 p = path[i] + d * (static_cast<double>(s) / steps);
      if (escaping && (p - path[0]).norm() <= impl_->escape_radius) continue;
      if (!boxFree(p, yaw)) return p;
    }
  }
  return std::nullopt;
}

}  // namespace swap::planner
