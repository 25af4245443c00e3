#include "sim/simulator.hpp"

namespace swap::sim {

Simulator::Simulator(World world, SimulatorParams params) : world_(std::move(world)), params_(std::move(params)) {
  caster_ = std::make_unique<RayCaster>(world_.soup, params_.threads);
  lidar_ = std::make_unique<Lidar>(*caster_, params_.lidar);
  camera_ = std::make_unique<CameraModel>(params_.camera);
  params_.vehicle.validate();
  checker_ = std::make_unique<CollisionChecker>(*caster_, params_.vehicle.box_size);
  coverage_ = std::make_unique<CoverageTracker>(world_, *caster_, *camera_, params_.coverage);
  vehicle_ = std::make_unique<VehicleModel>(params_.vehicle, world_.start, checker_.get());
  start_in_collision_ = vehicle_->state().in_collision;
}

void Simulator::resetVehicle(const Pose4& pose, double time_s) {
  vehicle_ = std::make_unique<VehicleModel>(params_.vehicle, pose, checker_.get(), time_s);
  start_in_collision_ = vehicle_->state().in_collision;
}

void Simulator::step(double dt) { vehicle_->step(dt); }

SegmentedScan Simulator::scanLidar() {
  return lidar_->scan(vehicle_->state().pose.toIsometry(), scan_seq_++, time());
}

size_t Simulator::takeCameraFrame() {
  const size_t fresh = coverage_->observe(cameraPose());
  const VehicleState& s = vehicle_->state();
  metrics_.add({s.time_s, coverage_->coveredFraction(), s.distance_flown_m, s.collisions});
  return fresh;
}

}  // namespace swap::sim
