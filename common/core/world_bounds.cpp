#include "core/world_bounds.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <vector>

#include "core/config.hpp"

namespace swap::core {

Aabb worldFileBounds(const std::string& world) {
  const std::string file = resolveDataPath(world).string();
  try {
    const auto doc = YAML::LoadFile(file);
    const auto lo = doc["bounds"]["min"].as<std::vector<double>>();
    const auto hi = doc["bounds"]["max"].as<std::vector<double>>();
    if (lo.size() != 3 || hi.size() != 3) throw std::runtime_error("bounds.min and bounds.max need 3 numbers each");
    return {Vec3(lo[0], lo[1], lo[2]), Vec3(hi[0], hi[1], hi[2])};
  } catch (const std::exception& e) {
    throw ConfigError(file, "bounds", std::string("cannot read bounds.min/max: ") + e.what());
  }
}

}  // namespace swap::core
