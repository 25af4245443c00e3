#include "planner/gain.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <thread>

namespace swap::planner {

void GainParams::validate() const {
  for (const auto* f : {&depth_sensor, &camera}) {
    if (!(f->hfov > 0 && f->hfov <= 2 * M_PI)) throw std::invalid_argument("frustum hfov must be in (0, 2 pi]");
    if (!(f->vfov > 0 && f->vfov <= M_PI)) throw std::invalid_argument("frustum vfov must be in (0, pi]");
    if (!(f->range > 0)) throw std::invalid_argument("frustum range must be > 0");
  }
  if (!(ray_step > 0 && ray_step < 0.5)) throw std::invalid_argument("ray_step must be in (0, 0.5) rad");
}

CountedCells::CountedCells(const OccupancyGrid& grid, double range, size_t max_local_cells) {
  // A ray ends at the first cell boundary beyond `range`: one cell more than range / resolution.
  reach_ = static_cast<int>(std::ceil(range / grid.resolution())) + 1;
  width_ = size_t(2 * reach_ + 1);
  local_ = width_ * width_ * width_ <= max_local_cells;
  if (local_) bits_.assign((width_ * width_ * width_ + 63) / 64, 0);
  else stamps_.assign(size_t(grid.sizeX()) * grid.sizeY() * grid.sizeZ(), 0);
}

void CountedCells::reset(const Index& centre) {
  if (local_) {
    std::fill(bits_.begin(), bits_.end(), 0);
    lo_ = {centre.x - reach_, centre.y - reach_, centre.z - reach_};
    return;
  }
  if (++stamp_ == 0) {  // wrapped: forget the old stamps
    std::fill(stamps_.begin(), stamps_.end(), 0);
    stamp_ = 1;
  }
}

GainEvaluator::GainEvaluator(const OccupancyGrid& grid, const GainParams& params, unsigned threads)
    : grid_(grid), params_(params), threads_(std::max(1u, threads)) {
  params.validate();
  depth_rays_ = rayDirections(params.depth_sensor);
  camera_rays_ = rayDirections(params.camera);
  const double range = std::max(params.depth_sensor.range, params.camera.range);
  counted_.assign(threads_, CountedCells(grid, range));
}

std::vector<core::Vec3> GainEvaluator::rayDirections(const Frustum& f) const {
  std::vector<core::Vec3> rays;
  const double step = params_.ray_step;
  const int n_el = std::max(1, static_cast<int>(std::round(f.vfov / step)));
  for (int e = 0; e <= n_el; ++e) {
    const double el = -0.5 * f.vfov + f.vfov * e / n_el;
    // Fewer azimuth samples towards the poles keeps the spacing on the sphere even.
    const double ring = f.hfov * std::max(0.05, std::cos(el));
    const int n_az = std::max(1, static_cast<int>(std::round(ring / step)));
    const bool full = f.hfov >= 2 * M_PI - 1e-9;
    for (int a = 0; a < n_az + (full ? 0 : 1); ++a) {
      const double az = full ? 2 * M_PI * a / n_az : -0.5 * f.hfov + f.hfov * a / std::max(1, n_az);
      rays.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }
  return rays;
}

double GainEvaluator::gainAt(const core::Vec3& p, double yaw, GainKind kind, CountedCells& counted) const {
  const auto& rays = kind == GainKind::kVolumetric ? depth_rays_ : camera_rays_;
  const double range = kind == GainKind::kVolumetric ? params_.depth_sensor.range : params_.camera.range;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(yaw, core::Vec3::UnitZ()).toRotationMatrix();
  const int nx = grid_.sizeX(), ny = grid_.sizeY(), nz = grid_.sizeZ();
  const size_t sy = size_t(nx), sz = size_t(nx) * size_t(ny);
  auto nextToFree = [&](const Index& i, size_t l) {  // outside the grid is unknown, never free
    return (i.x + 1 < nx && grid_.atLinear(l + 1) == Cell::kFree) || (i.x > 0 && grid_.atLinear(l - 1) == Cell::kFree) ||
           (i.y + 1 < ny && grid_.atLinear(l + sy) == Cell::kFree) || (i.y > 0 && grid_.atLinear(l - sy) == Cell::kFree) ||
           (i.z + 1 < nz && grid_.atLinear(l + sz) == Cell::kFree) || (i.z > 0 && grid_.atLinear(l - sz) == Cell::kFree);
  };
  const RayOrigin start = rayOrigin(grid_, p);
  if (!start.inside) return 0;  // no ray is cast from outside the grid
  counted.reset(start.index);
  double gain = 0;
  for (const auto& ray : rays) {
    if (kind == GainKind::kVolumetric) {
      traverseRay(grid_, start, rot * ray, range, [&](const Index& i, size_t l, Cell c) {
        if (c == Cell::kOccupied) return false;
        if (c == Cell::kUnknown && counted.firstVisit(i, l)) gain += 1;
        return true;
      });
      continue;
    }
    traverseRay(grid_, start, rot * ray, range, [&](const Index& i, size_t l, Cell c) {
      const bool surface_candidate = c == Cell::kUnknown || (c == Cell::kOccupied && !grid_.seenByCameraLinear(l));
      if (surface_candidate && nextToFree(i, l) && counted.firstVisit(i, l)) gain += 1;
      return c != Cell::kOccupied;
    });
  }
  return gain;
}

std::vector<double> GainEvaluator::evaluate(const std::vector<core::Vec3>& positions, const std::vector<double>& yaws,
                                            GainKind kind) {
  std::vector<double> gains(positions.size(), 0);
  auto work = [&](unsigned t) {
    for (size_t k = t; k < positions.size(); k += threads_) gains[k] = gainAt(positions[k], yaws[k], kind, counted_[t]);
  };
  if (threads_ == 1 || positions.size() < 4) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads_; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  }
  return gains;
}

double GainEvaluator::evaluateOne(const core::Vec3& position, double yaw, GainKind kind) {
  return evaluate({position}, {yaw}, kind).front();
}

void GainEvaluator::markCameraView(OccupancyGrid& grid, const core::Pose& camera, const Frustum& frustum,
                                   double ray_step) {
  GainParams p;
  p.camera = frustum;
  p.ray_step = ray_step;
  // Directions in the camera frame (x forward), rotated by the full camera orientation.
  const int n_el = std::max(1, static_cast<int>(std::round(frustum.vfov / ray_step)));
  const int n_az = std::max(1, static_cast<int>(std::round(frustum.hfov / ray_step)));
  const Eigen::Matrix3d rot = camera.orientation.toRotationMatrix();
  for (int e = 0; e <= n_el; ++e) {
    const double el = -0.5 * frustum.vfov + frustum.vfov * e / n_el;
    for (int a = 0; a <= n_az; ++a) {
      const double az = -0.5 * frustum.hfov + frustum.hfov * a / n_az;
      const core::Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      castRay(grid, camera.position, rot * d, frustum.range, [&](const Index& i, Cell c) {
        if (c != Cell::kOccupied) return true;
        grid.markSeenByCamera(i);
        return false;
      });
    }
  }
}

}  // namespace swap::planner
