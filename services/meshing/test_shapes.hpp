// Point clouds sampled from known shapes, with signed distances, for tests and the benchmark.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace swap::meshing::testing {

/// Surface samples with the exact outward normal at each (pre-noise) sample.
struct ShapeSample {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;
  std::function<float(const Eigen::Vector3f&)> signed_distance;  ///< > 0 outside
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
};

namespace detail {
inline void addNoise(ShapeSample& s, float sigma, std::mt19937& rng) {
  std::normal_distribution<float> noise(0.0f, sigma);
  for (auto& p : s.points) p += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
}
}  // namespace detail

/// Uniform samples on a sphere.
inline ShapeSample sampleSphere(const Eigen::Vector3f& centre, float radius, std::size_t n, float noise_sigma,
                                unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  ShapeSample s;
  s.centre = centre;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3f d(gauss(rng), gauss(rng), gauss(rng));
    d.normalize();
    s.points.push_back(centre + radius * d);
    s.normals.push_back(d);
  }
  detail::addNoise(s, noise_sigma, rng);
  s.signed_distance = [centre, radius](const Eigen::Vector3f& p) { return (p - centre).norm() - radius; };
  return s;
}

/// Uniform samples on the surface of an axis-aligned box.
inline ShapeSample sampleBox(const Eigen::Vector3f& centre, const Eigen::Vector3f& half, std::size_t n,
                             float noise_sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  const float area[3] = {half.y() * half.z(), half.x() * half.z(), half.x() * half.y()};  // faces normal to x, y, z
  std::discrete_distribution<int> pick_axis({area[0], area[1], area[2]});
  std::bernoulli_distribution pick_sign(0.5);
  ShapeSample s;
  s.centre = centre;
  for (std::size_t i = 0; i < n; ++i) {
    const int axis = pick_axis(rng);
    const float sign = pick_sign(rng) ? 1.0f : -1.0f;
    Eigen::Vector3f local(unit(rng) * half.x(), unit(rng) * half.y(), unit(rng) * half.z());
    local[axis] = sign * half[axis];
    Eigen::Vector3f normal = Eigen::Vector3f::Zero();
    normal[axis] = sign;
    s.points.push_back(centre + local);
    s.normals.push_back(normal);
  }
  detail::addNoise(s, noise_sigma, rng);
  s.signed_distance = [centre, half](const Eigen::Vector3f& p) {
    const Eigen::Vector3f q = (p - centre).cwiseAbs() - half;
    return q.cwiseMax(0.0f).norm() + std::min(q.maxCoeff(), 0.0f);
  };
  return s;
}

/// Uniform samples on a closed cylinder (side + both caps), axis along z from base_centre up.
inline ShapeSample sampleCylinder(const Eigen::Vector3f& base_centre, float radius, float height, std::size_t n,
                                  float noise_sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float side = 2.0f * static_cast<float>(M_PI) * radius * height;
  const float cap = static_cast<float>(M_PI) * radius * radius;
  std::discrete_distribution<int> pick({side, cap, cap});
  ShapeSample s;
  s.centre = base_centre + Eigen::Vector3f(0, 0, 0.5f * height);
  for (std::size_t i = 0; i < n; ++i) {
    const int part = pick(rng);
    const float angle = 2.0f * static_cast<float>(M_PI) * unit(rng);
    const Eigen::Vector3f radial(std::cos(angle), std::sin(angle), 0.0f);
    if (part == 0) {
      s.points.push_back(base_centre + radius * radial + Eigen::Vector3f(0, 0, height * unit(rng)));
      s.normals.push_back(radial);
    } else {
      const float r = radius * std::sqrt(unit(rng));
      const float z = part == 1 ? 0.0f : height;
      s.points.push_back(base_centre + r * radial + Eigen::Vector3f(0, 0, z));
      s.normals.push_back(Eigen::Vector3f(0, 0, part == 1 ? -1.0f : 1.0f));
    }
  }
  detail::addNoise(s, noise_sigma, rng);
  s.signed_distance = [base_centre, radius, height](const Eigen::Vector3f& p) {
    const Eigen::Vector3f q = p - base_centre;
    const float dr = std::hypot(q.x(), q.y()) - radius;
    const float dz = std::abs(q.z() - 0.5f * height) - 0.5f * height;
    return std::hypot(std::max(dr, 0.0f), std::max(dz, 0.0f)) + std::min(std::max(dr, dz), 0.0f);
  };
  return s;
}

/// Horizontal vessel: cylinder along x with hemispherical heads (a capsule), centred at centre.
inline ShapeSample sampleHorizontalVessel(const Eigen::Vector3f& centre, float radius, float length, std::size_t n,
                                          float noise_sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  const float side = 2.0f * static_cast<float>(M_PI) * radius * length;
  const float heads = 4.0f * static_cast<float>(M_PI) * radius * radius;
  std::discrete_distribution<int> pick({side, heads});
  ShapeSample s;
  s.centre = centre;
  const float half = 0.5f * length;
  for (std::size_t i = 0; i < n; ++i) {
    if (pick(rng) == 0) {
      const float angle = 2.0f * static_cast<float>(M_PI) * unit(rng);
      const Eigen::Vector3f radial(0.0f, std::cos(angle), std::sin(angle));
      s.points.push_back(centre + Eigen::Vector3f(length * (unit(rng) - 0.5f), 0, 0) + radius * radial);
      s.normals.push_back(radial);
    } else {
      Eigen::Vector3f d(gauss(rng), gauss(rng), gauss(rng));
      d.normalize();
      const float end = d.x() >= 0.0f ? half : -half;
      s.points.push_back(centre + Eigen::Vector3f(end, 0, 0) + radius * d);
      s.normals.push_back(d);
    }
  }
  detail::addNoise(s, noise_sigma, rng);
  s.signed_distance = [centre, radius, half](const Eigen::Vector3f& p) {
    Eigen::Vector3f q = p - centre;
    q.x() = std::max(std::abs(q.x()) - half, 0.0f);
    return q.norm() - radius;
  };
  return s;
}

/// Keeps the samples for which keep(point) is true.
inline ShapeSample filterSamples(const ShapeSample& in, const std::function<bool(const Eigen::Vector3f&)>& keep) {
  ShapeSample out;
  out.signed_distance = in.signed_distance;
  out.centre = in.centre;
  for (std::size_t i = 0; i < in.points.size(); ++i) {
    if (keep(in.points[i])) {
      out.points.push_back(in.points[i]);
      out.normals.push_back(in.normals[i]);
    }
  }
  return out;
}

}  // namespace swap::meshing::testing
