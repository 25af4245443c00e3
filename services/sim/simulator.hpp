// The whole simulated robot in one object: world, ray caster, lidar, camera with the coverage
// metric, vehicle with collision counting, and the metrics log. Stepped by the caller (a DDS
// node, the replay, a test); never sleeps and never reads the wall clock.
#pragma once

#include "sim/camera.hpp"
#include "sim/collision.hpp"
#include "sim/coverage.hpp"
#include "sim/lidar.hpp"
#include "sim/metrics.hpp"
#include "sim/ray_caster.hpp"
#include "sim/vehicle.hpp"
#include "sim/world.hpp"

#include <memory>

namespace swap::core {
class Config;
}

namespace swap::sim {

/// Sensor, vehicle and metric parameters of a simulator.
struct SimulatorParams {
  LidarParams lidar;
  CameraParams camera;
  CoverageParams coverage;
  VehicleParams vehicle;
  int threads = 0;  ///< ray casting threads, 0 = all cores

  /// From a swap_sim config (lidar, camera, vehicle, coverage, seed, threads); core::ConfigError
  /// naming the key when a value is missing, out of range or inconsistent.
  static SimulatorParams fromConfig(const core::Config& config);
};

/// Simulated robot in a world. Time advances only through step().
class Simulator {
 public:
  /// Builds everything; the vehicle starts at world.start. Throws std::invalid_argument on bad params.
  Simulator(World world, SimulatorParams params);

  /// Puts a fresh vehicle (no path, zero distance and collisions) at a pose and time.
  void resetVehicle(const Pose4& pose, double time_s);
  /// Advances the vehicle by dt seconds.
  void step(double dt);
  /// Lidar scan from the current pose, stamped with the current time; seq increments per scan.
  SegmentedScan scanLidar();
  /// Takes a camera frame: marks the surface seen from the current pose, appends a metrics sample,
  /// returns the number of newly seen elements.
  size_t takeCameraFrame();

  /// Puts the vehicle (hovering), the scan counter and the ground-truth metric back into a saved
  /// state; std::invalid_argument if it does not fit this world.
  void restore(const VehicleState& vehicle, uint64_t scan_seq, const std::vector<uint32_t>& seen,
               std::vector<MetricsSample> samples);

  double time() const { return vehicle_->state().time_s; }
  uint64_t scanSeq() const { return scan_seq_; }
  const World& world() const { return world_; }
  const RayCaster& caster() const { return *caster_; }
  const Lidar& lidar() const { return *lidar_; }
  const CameraModel& camera() const { return *camera_; }
  const CollisionChecker& collisionChecker() const { return *checker_; }
  const CoverageTracker& coverage() const { return *coverage_; }
  VehicleModel& vehicle() { return *vehicle_; }
  const VehicleModel& vehicle() const { return *vehicle_; }
  const MetricsLog& metrics() const { return metrics_; }
  size_t cameraFrames() const { return metrics_.samples().size(); }
  /// Camera pose in the world for the current vehicle pose.
  Eigen::Isometry3d cameraPose() const {
    return camera_->cameraPose(vehicle_->state().pose.toIsometry(), vehicle_->state().camera_pitch);
  }
  /// The vehicle was in collision at its start pose.
  bool startInCollision() const { return start_in_collision_; }

 private:
  World world_;
  SimulatorParams params_;
  std::unique_ptr<RayCaster> caster_;
  std::unique_ptr<Lidar> lidar_;
  std::unique_ptr<CameraModel> camera_;
  std::unique_ptr<CollisionChecker> checker_;
  std::unique_ptr<CoverageTracker> coverage_;
  std::unique_ptr<VehicleModel> vehicle_;
  MetricsLog metrics_;
  uint64_t scan_seq_ = 0;
  bool start_in_collision_ = false;
};

}  // namespace swap::sim
