#include "sim/sim_checkpoint.hpp"

#include "core/json_state.hpp"
#include "sim/simulator.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

namespace swap::sim {
namespace {

World smallWorld() { return loadWorld(std::string(SWAP_SOURCE_DIR) + "/config/worlds/small_test.yaml"); }

SimulatorParams smallParams() {
  SimulatorParams p;
  p.lidar.sensor.channels = 8;
  p.lidar.sensor.columns = 64;
  return p;
}

// A simulator some way into a flight, with surface seen.
Simulator flownSimulator() {
  Simulator sim(smallWorld(), smallParams());
  sim.vehicle().setPath({{-3.0, -0.5, 1.5, 0.0}}, 7, {0.1});
  for (int i = 0; !sim.vehicle().state().arrived; ++i) {
    sim.step(0.05);
    if (i % 5 == 0) sim.scanLidar();
  }
  sim.takeCameraFrame();
  return sim;
}

SimCheckpoint checkpointOf(const Simulator& sim) {
  SimCheckpoint cp;
  cp.world = "small_test.yaml";
  cp.surface_elements = sim.coverage().elements().size();
  cp.taken_at_s = sim.time();
  cp.resume_at_s = sim.time() + 0.5;
  cp.vehicle = sim.vehicle().state();
  cp.scan_seq = sim.scanSeq();
  cp.state_seq = 41;
  cp.next_scan_s = 2.5;
  cp.next_frame_s = 2.2;
  cp.next_state_s = 2.05;
  cp.explored_volume_m3 = 123.5;
  cp.seen = sim.coverage().seenElements();
  cp.samples = sim.metrics().samples();
  return cp;
}

TEST(SimCheckpoint, ARestoredSimulatorGoesOnWhereItWasHovering) {
  const Simulator flown = flownSimulator();
  ASSERT_GT(flown.coverage().coveredFraction(), 0.0);
  ASSERT_GT(flown.vehicle().state().distance_flown_m, 0.5);
  const SimCheckpoint cp = decodeSimCheckpoint(encodeSimCheckpoint(checkpointOf(flown)));

  Simulator restored(smallWorld(), smallParams());
  restored.restore(cp.vehicle, cp.scan_seq, cp.seen, cp.samples);
  const auto& a = flown.vehicle().state();
  const auto& b = restored.vehicle().state();
  EXPECT_DOUBLE_EQ(b.time_s, cp.resume_at_s);  // the clock goes on, never back
  EXPECT_EQ(b.pose.position(), a.pose.position());
  EXPECT_DOUBLE_EQ(b.pose.yaw, a.pose.yaw);
  EXPECT_DOUBLE_EQ(b.camera_pitch, a.camera_pitch);
  EXPECT_DOUBLE_EQ(b.distance_flown_m, a.distance_flown_m);
  EXPECT_EQ(b.collisions, a.collisions);
  EXPECT_EQ(b.path_id, 0u);  // hovering, no path
  EXPECT_TRUE(b.arrived);
  EXPECT_EQ(b.velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(restored.scanSeq(), flown.scanSeq());
  EXPECT_EQ(restored.coverage().seenElements(), flown.coverage().seenElements());
  EXPECT_DOUBLE_EQ(restored.coverage().coveredFraction(), flown.coverage().coveredFraction());
  EXPECT_EQ(restored.metrics().samples().size(), flown.metrics().samples().size());
  EXPECT_DOUBLE_EQ(restored.metrics().samples().back().coverage_fraction,
                   flown.metrics().samples().back().coverage_fraction);
  for (const auto& [id, c] : flown.coverage().perSemantic())
    EXPECT_DOUBLE_EQ(restored.coverage().perSemantic().at(id).seen_area_m2, c.seen_area_m2) << "semantic " << id;
}

TEST(SimCheckpoint, SavedAtomicallyAndLoadedBack) {
  const auto dir = std::filesystem::temp_directory_path() / ("sim_checkpoint_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "checkpoint.json").string();
  EXPECT_FALSE(loadSimCheckpoint(path));
  const SimCheckpoint cp = checkpointOf(flownSimulator());
  saveSimCheckpoint(path, cp);
  const auto back = loadSimCheckpoint(path);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->seen, cp.seen);
  EXPECT_EQ(back->scan_seq, cp.scan_seq);
  EXPECT_EQ(back->state_seq, cp.state_seq);
  EXPECT_DOUBLE_EQ(back->next_frame_s, cp.next_frame_s);
  EXPECT_DOUBLE_EQ(back->explored_volume_m3, cp.explored_volume_m3);
  std::filesystem::remove_all(dir);
}

TEST(SimCheckpoint, BadFilesNameTheField) {
  const std::string good = encodeSimCheckpoint(checkpointOf(flownSimulator()));
  const auto error = [](const std::string& text) {
    try {
      decodeSimCheckpoint(text);
    } catch (const core::StateFileError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error("{"), "accepted");
  auto doc = nlohmann::json::parse(good);
  auto with = [&](auto change) {
    auto d = doc;
    change(d);
    return error(d.dump());
  };
  EXPECT_EQ(with([](auto& d) { d["version"] = 99; }), "checkpoint.version: 99 is not the supported 1");
  EXPECT_EQ(with([](auto& d) { d["vehicle"].erase("pose"); }), "checkpoint.vehicle.pose: missing");
  EXPECT_EQ(with([](auto& d) { d["vehicle"]["pose"][2] = "up"; }), "checkpoint.vehicle.pose[2]: must be a number");
  EXPECT_EQ(with([](auto& d) { d["resume_at_s"] = -1; }), "checkpoint.resume_at_s: must not be before taken_at_s");
  // Seen runs beyond the world, overlapping, or a huge count: refused before any allocation.
  EXPECT_NE(with([](auto& d) { d["seen_runs"].push_back({d["surface_elements"], 1}); }).find("checkpoint.seen_runs["),
            std::string::npos);
  EXPECT_NE(with([](auto& d) { d["seen_runs"] = {{5, 3}, {6, 1}}; }).find("must ascend"), std::string::npos);
  EXPECT_NE(with([](auto& d) { d["surface_elements"] = uint64_t(1) << 40; }).find("checkpoint.surface_elements"),
            std::string::npos);
  EXPECT_NE(with([](auto& d) { d["samples"][0] = {1, 2}; }).find("checkpoint.samples[0]: must have 4"),
            std::string::npos);
}

TEST(SimCheckpoint, AStateThatDoesNotFitTheWorldChangesNothing) {
  Simulator sim(smallWorld(), smallParams());
  const auto before = sim.vehicle().state().pose.position();
  VehicleState v;
  v.pose = {1, 2, 3, 0};
  EXPECT_THROW(sim.restore(v, 3, {static_cast<uint32_t>(sim.coverage().elements().size())}, {}),
               std::invalid_argument);
  EXPECT_EQ(sim.vehicle().state().pose.position(), before);
  EXPECT_EQ(sim.coverage().coveredFraction(), 0.0);
  sim.takeCameraFrame();
  const double seen = sim.coverage().coveredFraction();
  v.pose.x = std::nan("");
  EXPECT_THROW(sim.restore(v, 3, {}, {}), std::invalid_argument);
  EXPECT_EQ(sim.coverage().coveredFraction(), seen);
}

}  // namespace
}  // namespace swap::sim
