#include "bench/bench_support.hpp"

#include "core/config.hpp"

namespace swap::bench {

std::string defaultWorldFile() { return core::dataFile("worlds/chemical_plant.yaml").string(); }

SimLidarSource::SimLidarSource(const std::string& world_file, size_t scans)
    : world_(sim::loadWorld(world_file)),
      caster_(world_.soup),
      lidar_(caster_, sim::LidarParams{}),
      name_("swap_sim lidar in " + world_file),
      poses_(lidarPoses(world_, caster_, scans)) {}

mapping::RawCloud SimLidarSource::scan(size_t i) const { return toRawCloud(lidar_.scan(poses_[i], i), maxRangeM()); }

mapping::Bounds SimLidarSource::bounds() const {
  const auto& b = world_.bounds;
  return {octomap::point3d(float(b.min().x()), float(b.min().y()), float(b.min().z())),
          octomap::point3d(float(b.max().x()), float(b.max().y()), float(b.max().z()))};
}

}  // namespace swap::bench
