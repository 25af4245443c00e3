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

double hashedUniform(uint64_t seed, uint64_t stream, uint64_t index) {
  return static_cast<double>(splitmix64(seed ^ splitmix64(stream ^ splitmix64(index ^ 0xA5A5A5A5ull))) >> 11) /
         9007199254740992.0;
}

void LidarParams::validate() const {
  sensor.validate();
  core::ParamCheck().rule("mount", mount.matrix().allFinite(), "must be finite").done();
}

size_t SegmentedScan::returnCount() const {
  size_t n = 0;
  for (uint8_t f : no_return) n += f == 0;
  return n;
}

namespace {

// Noise streams: each imperfection draws from its own, so that enabling one leaves the others'.
enum Stream : uint64_t { kDropout = 1, kMixed, kMixedAt, kLabel, kLabelPick, kStreams };

Eigen::Vector3f unit(double elevation, double azimuth) {
  return {static_cast<float>(std::cos(elevation) * std::cos(azimuth)),
          static_cast<float>(std::cos(elevation) * std::sin(azimuth)), static_cast<float>(std::sin(elevation))};
}

}  // namespace

Lidar::Lidar(const RayCaster& caster, LidarParams params, std::vector<int32_t> labels)
    : caster_(caster), params_(std::move(params)), labels_(std::move(labels)) {
  params_.validate();
  const auto& s = params_.sensor;
  const double deg = M_PI / 180.0;
  const double h = s.horizontal_fov_deg * deg, el_lo = s.min_elevation_deg * deg, el_hi = s.max_elevation_deg * deg;
  switch (s.pattern) {
    case sensor::Pattern::kSpinning: {
      rows_ = s.channels;
      cols_ = s.columns;
      const bool full_circle = s.allAround();
      for (int c = 0; c < rows_; ++c) {
        const double elevation = rows_ == 1 ? 0.5 * (el_lo + el_hi) : el_lo + (el_hi - el_lo) * c / (rows_ - 1);
        for (int k = 0; k < cols_; ++k) {
          // A full circle must not repeat its first column at +180 deg.
          const double azimuth =
              cols_ == 1 ? 0.0 : (full_circle ? -M_PI + h * k / cols_ : -h / 2.0 + h * k / (cols_ - 1));
          grid_.push_back(unit(elevation, azimuth));
        }
      }
      break;
    }
    case sensor::Pattern::kPinhole: {
      // Pixel centres of every cast_stride-th row and column of the image, through a pinhole.
      const int n = s.cast_stride;
      rows_ = (s.channels + n - 1) / n;
      cols_ = (s.columns + n - 1) / n;
      const double th = std::tan(h / 2), tv = std::tan(el_hi);
      for (int r = 0; r < rows_; ++r) {
        const double v = std::min(s.channels - 1.0, r * n + 0.5 * (n - 1)) + 0.5;  // image row from the bottom
        for (int k = 0; k < cols_; ++k) {
          const double u = std::min(s.columns - 1.0, k * n + 0.5 * (n - 1)) + 0.5;  // image column from the left
          grid_.push_back(Eigen::Vector3f(1.0f, static_cast<float>(th * (1 - 2 * u / s.columns)),
                                          static_cast<float>(tv * (2 * v / s.channels - 1)))
                              .normalized());
        }
      }
      break;
    }
    case sensor::Pattern::kRosette:
      rows_ = 1;
      cols_ = s.columns;
      break;
  }
  constexpr int kTile = 4;
  trace_order_.reserve(size_t(rows_) * cols_);
  for (int c0 = 0; c0 < rows_; c0 += kTile)
    for (int k0 = 0; k0 < cols_; k0 += kTile)
      for (int c = c0; c < std::min(rows_, c0 + kTile); ++c)
        for (int k = k0; k < std::min(cols_, k0 + kTile); ++k)
          trace_order_.push_back(static_cast<uint32_t>(c) * cols_ + k);
}

std::vector<Eigen::Vector3f> Lidar::directions(uint64_t seq) const {
  if (params_.sensor.pattern != sensor::Pattern::kRosette) return grid_;
  // The R2 sequence (Roberts 2018) over azimuth and sin(elevation): uniform per solid angle, never
  // repeating, each frame taking up where the last one ended.
  const auto& s = params_.sensor;
  const double deg = M_PI / 180.0, h = s.horizontal_fov_deg * deg;
  const double z_lo = std::sin(s.min_elevation_deg * deg), z_hi = std::sin(s.max_elevation_deg * deg);
  constexpr double kA1 = 0.7548776662466927, kA2 = 0.5698402909980532;
  std::vector<Eigen::Vector3f> dirs(static_cast<size_t>(cols_));
  const uint64_t first = seq * uint64_t(cols_);
  for (int k = 0; k < cols_; ++k) {
    const double g = static_cast<double>(first + uint64_t(k));
    const double u = std::fmod(0.5 + kA1 * g, 1.0), w = std::fmod(0.5 + kA2 * g, 1.0);
    const double azimuth = s.allAround() ? -M_PI + 2 * M_PI * u : -h / 2 + h * u;
    dirs[size_t(k)] = unit(std::asin(z_lo + (z_hi - z_lo) * w), azimuth);
  }
  return dirs;
}

SegmentedScan Lidar::scan(const Eigen::Isometry3d& body_pose, uint64_t seq, double stamp, int threads) const {
  if (!body_pose.matrix().allFinite()) throw std::invalid_argument("Lidar::scan: pose is not finite");
  SegmentedScan out;
  out.seq = seq;
  out.stamp = stamp;
  out.sensor_pose = body_pose * params_.mount;
  const Eigen::Matrix3f rot = out.sensor_pose.linear().cast<float>();
  const Eigen::Vector3f origin = out.sensor_pose.translation().cast<float>();
  const auto max_range = static_cast<float>(params_.sensor.max_range_m);
  const std::vector<Eigen::Vector3f> rosette =
      params_.sensor.pattern == sensor::Pattern::kRosette ? directions(seq) : std::vector<Eigen::Vector3f>{};
  const std::vector<Eigen::Vector3f>& dirs = rosette.empty() ? grid_ : rosette;

  // Rays are cast in trace order (4 x 4 tiles of neighbouring rays, coherent packets of 16) and
  // results stored back at their channel-major index.
  // Scratch buffers are reused per thread: fresh multi-megabyte allocations per scan cost more in
  // page faults than the casting itself.
  thread_local std::vector<Ray> rays;
  thread_local std::vector<RayHit> hits;
  rays.resize(dirs.size());
  for (size_t j = 0; j < rays.size(); ++j) rays[j] = {origin, rot * dirs[trace_order_[j]], max_range};
  caster_.castBatch(rays, hits, threads);

  const bool noisy = params_.sensor.noise.any();
  thread_local std::vector<float> ranges;  // per channel-major index: the hit's range, < 0 for none
  ranges.assign(noisy ? rays.size() : 0, -1.0f);
  thread_local std::vector<float> incidence_cos;
  incidence_cos.resize(noisy ? rays.size() : 0);
  out.points.resize(rays.size());
  out.semantic_ids.resize(rays.size());
  out.no_return.resize(rays.size());
  for (size_t j = 0; j < rays.size(); ++j) {
    const size_t i = trace_order_[j];
    if (hits[j].hit) {
      out.points[i] = origin + hits[j].distance * rays[j].direction;
      out.semantic_ids[i] = hits[j].semantic_id;
      out.no_return[i] = 0;
      if (noisy) {
        ranges[i] = hits[j].distance;
        incidence_cos[i] = std::abs(hits[j].normal.dot(rays[j].direction));
      }
    } else {
      out.points[i] = origin + max_range * rays[j].direction;
      out.semantic_ids[i] = 0;
      out.no_return[i] = 1;
    }
  }
  if (noisy) applyNoise(out, dirs, rot, origin, ranges, incidence_cos);
  return out;
}

int32_t Lidar::otherLabel(int32_t label, double u) const {
  const auto others = labels_.size() - static_cast<size_t>(std::count(labels_.begin(), labels_.end(), label));
  if (others == 0) return 0;
  size_t k = std::min(others - 1, static_cast<size_t>(u * static_cast<double>(others)));
  for (int32_t l : labels_)
    if (l != label && k-- == 0) return l;
  return 0;
}

void Lidar::applyNoise(SegmentedScan& out, const std::vector<Eigen::Vector3f>& dirs, const Eigen::Matrix3f& rot,
                       const Eigen::Vector3f& origin, const std::vector<float>& ranges,
                       const std::vector<float>& incidence_cos) const {
  const auto& n = params_.sensor.noise;
  const uint64_t seed = params_.seed, seq = out.seq;
  auto draw = [&](Stream stream, size_t i) { return hashedUniform(seed, seq * kStreams + stream, i); };
  const float grazing_cos = static_cast<float>(std::cos(n.grazing_limit_deg * M_PI / 180.0));
  const bool grid = params_.sensor.pattern != sensor::Pattern::kRosette;
  const bool wraps = params_.sensor.pattern == sensor::Pattern::kSpinning && params_.sensor.allAround();
  std::vector<uint8_t> keep(ranges.size(), 1);
  for (size_t i = 0; i < ranges.size(); ++i) {
    if (ranges[i] < 0) continue;  // no return: nothing to perturb
    if (draw(kDropout, i) < n.dropout || incidence_cos[i] < grazing_cos) {
      keep[i] = 0;
      continue;
    }
    double range = ranges[i];
    int32_t label = out.semantic_ids[i];
    // A mixed pixel: the beam's footprint straddles a depth edge to a neighbouring column's surface
    // behind it, and the return lands between the two (with no reliable label).
    if (grid) {
      const size_t col = i % size_t(cols_), cols = size_t(cols_);
      const size_t next = col + 1 < cols ? i + 1 : wraps ? i + 1 - cols : i;
      const size_t prev = col > 0 ? i - 1 : wraps ? i + cols - 1 : i;
      const float behind = std::max(next != i ? ranges[next] : -1.0f, prev != i ? ranges[prev] : -1.0f);
      if (behind - range > n.edge_jump_m && draw(kMixed, i) < n.mixed_pixels) {
        range += draw(kMixedAt, i) * (behind - range);
        label = 0;
      }
    }
    range = std::max(0.0, range + n.sigma(range) * hashedGaussian(seed, seq, i));
    if (label != 0) {
      const double u = draw(kLabel, i);
      if (u < n.unlabelled) {
        label = 0;
      } else if (u < n.unlabelled + n.mislabelled) {
        label = otherLabel(label, draw(kLabelPick, i));
      }
    }
    out.semantic_ids[i] = label;
    out.points[i] = origin + static_cast<float>(range) * (rot * dirs[i]);
  }
  // The missing returns leave the scan (order kept).
  size_t w = 0;
  for (size_t i = 0; i < keep.size(); ++i) {
    if (!keep[i]) continue;
    out.points[w] = out.points[i];
    out.semantic_ids[w] = out.semantic_ids[i];
    out.no_return[w] = out.no_return[i];
    ++w;
  }
  out.points.resize(w);
  out.semantic_ids.resize(w);
  out.no_return.resize(w);
}

}  // namespace swap::sim
