#include "sim/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/params.hpp"

namespace swap::sim {
namespace {

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

double hashedGaussian(uint64_t seed, uint64_t stream, uint64_t index) {
  const uint64_t h1 = splitmix64(seed ^ splitmix64(stream ^ splitmix64(index)));
  const uint64_t h2 = splitmix64(h1);
  // Box-Muller on two uniforms in (0, 1].
  const double u1 = (static_cast<double>(h1 >> 11) + 1.0) / 9007199254740992.0;
  const double u2 = static_cast<double>(h2 >> 11) / 9007199254740992.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

void LidarParams::validate() const {
  core::ParamCheck()
      .range("horizontal_fov_deg", horizontal_fov_deg, {1, 360})
      .range("vertical_fov_deg", vertical_fov_deg, {1, 180})
      .range("channels", channels, {1, 1024})
      .range("points_per_revolution", points_per_revolution, {1, 16384})
      .range("max_range_m", max_range_m, {0.5, 1000})
      .range("range_noise_sigma_m", range_noise_sigma_m, {0, 1})
      .range("rate_hz", rate_hz, {0.1, 100})
      .rule("mount", mount.matrix().allFinite(), "must be finite")
      .done();
}

size_t SegmentedScan::returnCount() const {
  size_t n = 0;
  for (uint8_t f : no_return) n += f == 0;
  return n;
}

Lidar::Lidar(const RayCaster& caster, LidarParams params) : caster_(caster), params_(std::move(params)) {
  params_.validate();
  const double deg = M_PI / 180.0;
  const int rows = params_.channels;
  const int cols = params_.points_per_revolution;
  const bool full_circle = params_.horizontal_fov_deg >= 360.0;
  const double h = params_.horizontal_fov_deg * deg;
  const double v = params_.vertical_fov_deg * deg;
  directions_.reserve(static_cast<size_t>(rows) * cols);
  for (int c = 0; c < rows; ++c) {
    const double elevation = rows == 1 ? 0.0 : -v / 2.0 + v * c / (rows - 1);
    for (int k = 0; k < cols; ++k) {
      // A full circle must not repeat its first column at +180 deg.
      const double azimuth = cols == 1 ? 0.0 : (full_circle ? -M_PI + h * k / cols : -h / 2.0 + h * k / (cols - 1));
      directions_.emplace_back(static_cast<float>(std::cos(elevation) * std::cos(azimuth)),
                               static_cast<float>(std::cos(elevation) * std::sin(azimuth)),
                               static_cast<float>(std::sin(elevation)));
    }
  }
  constexpr int kTile = 4;
  trace_order_.reserve(directions_.size());
  for (int c0 = 0; c0 < rows; c0 += kTile)
    for (int k0 = 0; k0 < cols; k0 += kTile)
      for (int c = c0; c < std::min(rows, c0 + kTile); ++c)
        for (int k = k0; k < std::min(cols, k0 + kTile); ++k)
          trace_order_.push_back(static_cast<uint32_t>(c) * cols + k);
}

SegmentedScan Lidar::scan(const Eigen::Isometry3d& body_pose, uint64_t seq, double stamp, int threads) const {
  if (!body_pose.matrix().allFinite()) throw std::invalid_argument("Lidar::scan: pose is not finite");
  SegmentedScan out;
  out.seq = seq;
  out.stamp = stamp;
  out.sensor_pose = body_pose * params_.mount;
  const Eigen::Matrix3f rot = out.sensor_pose.linear().cast<float>();
  const Eigen::Vector3f origin = out.sensor_pose.translation().cast<float>();
  const auto max_range = static_cast<float>(params_.max_range_m);

  // Rays are cast in trace order (4 x 4 tiles of neighbouring rays, coherent packets of 16) and
  // results stored back at their channel-major index.
  // Scratch buffers are reused per thread: fresh multi-megabyte allocations per scan cost more in
  // page faults than the casting itself.
  thread_local std::vector<Ray> rays;
  thread_local std::vector<RayHit> hits;
  rays.resize(directions_.size());
  for (size_t j = 0; j < rays.size(); ++j) rays[j] = {origin, rot * directions_[trace_order_[j]], max_range};
  caster_.castBatch(rays, hits, threads);

  out.points.resize(rays.size());
  out.semantic_ids.resize(rays.size());
  out.no_return.resize(rays.size());
  for (size_t j = 0; j < rays.size(); ++j) {
    const size_t i = trace_order_[j];
    if (hits[j].hit) {
      double range = hits[j].distance;
      if (params_.range_noise_sigma_m > 0.0)
        range = std::max(0.0, range + params_.range_noise_sigma_m * hashedGaussian(params_.seed, seq, i));
      out.points[i] = origin + static_cast<float>(range) * rays[j].direction;
      out.semantic_ids[i] = hits[j].semantic_id;
      out.no_return[i] = 0;
    } else {
      out.points[i] = origin + max_range * rays[j].direction;
      out.semantic_ids[i] = 0;
      out.no_return[i] = 1;
    }
  }
  return out;
}

}  // namespace swap::sim
