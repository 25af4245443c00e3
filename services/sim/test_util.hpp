// Helpers shared by the simulator tests: build worlds from YAML text or raw triangles.
#pragma once

#include "sim/world.hpp"

#include <string>

namespace swap::sim::test {

/// World from YAML text (mesh paths relative to the temp dir).
inline World worldFromYaml(const std::string& yaml, const std::string& name = "test.yaml") {
  return parseWorld(yaml, name, ".");
}

/// Appends one triangle (counter-clockwise from the side its normal points to).
inline void addTriangle(World& w, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        int32_t semantic) {
  const auto base = static_cast<uint32_t>(w.soup.vertices.size());
  w.soup.vertices.insert(w.soup.vertices.end(), {a, b, c});
  w.soup.triangles.push_back({base, base + 1, base + 2});
  w.soup.triangle_object.push_back(0);
  w.soup.triangle_semantic.push_back(semantic);
}

/// Square of side `size` in the plane x = x0 with normal +x (or -x), centred at (x0, 0, z0).
inline void addSquareFacingX(World& w, double x0, double size, double z0, int32_t semantic, bool facing_plus_x = true) {
  const double h = size / 2.0;
  const Eigen::Vector3d p00(x0, -h, z0 - h), p10(x0, h, z0 - h), p11(x0, h, z0 + h), p01(x0, -h, z0 + h);
  if (facing_plus_x) {
    addTriangle(w, p00, p10, p11, semantic);
    addTriangle(w, p00, p11, p01, semantic);
  } else {
    addTriangle(w, p00, p11, p10, semantic);
    addTriangle(w, p00, p01, p11, semantic);
  }
}

}  // namespace swap::sim::test
