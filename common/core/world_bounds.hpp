#pragma once
// The exploration bounds of a simulated world file (its `bounds: {min: [..], max: [..]}`), for
// the services that take their bounds from the world the simulator flies (mapping, the vehicle
// bridge's geofence) instead of their own config.

#include <string>

#include "core/geometry.hpp"

namespace swap::core {

/// Resolves `world` as the simulator does (the working directory, else /etc/swap/, else the
/// data dir) and reads its bounds; ConfigError naming the file and `bounds` when it cannot.
Aabb worldFileBounds(const std::string& world);

}  // namespace swap::core
