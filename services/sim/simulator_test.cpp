#include "sim/simulator.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>

namespace swap::sim {
namespace {

World smallWorld() { return loadWorld(std::string(SWAP_SOURCE_DIR) + "/config/worlds/small_test.yaml"); }

TEST(Simulator, StepsScansAndFramesWithoutAClock) {
  SimulatorParams p;
  p.lidar.sensor.channels = 16;
  p.lidar.sensor.columns = 256;
  Simulator sim(smallWorld(), p);
  EXPECT_FALSE(sim.startInCollision());
  EXPECT_DOUBLE_EQ(sim.time(), 0.0);

  const SegmentedScan first = sim.scanLidar();
  EXPECT_EQ(first.seq, 0u);
  EXPECT_EQ(first.size(), 16u * 256u);
  std::set<int32_t> ids(first.semantic_ids.begin(), first.semantic_ids.end());
  EXPECT_TRUE(ids.count(1));  // the cabinet is in plain view of the start
  EXPECT_TRUE(ids.count(0));  // ground and wall
  EXPECT_GT(first.returnCount(), first.size() / 5);  // the upper half mostly sees sky
  EXPECT_LT(first.returnCount(), first.size());

  // Fly up to the cabinet's face and look at it.
  sim.vehicle().setPath({{-3.0, -0.5, 1.5, 0.0}});
  while (!sim.vehicle().state().arrived) sim.step(0.05);
  EXPECT_GT(sim.time(), 1.0);
  EXPECT_EQ(sim.scanLidar().seq, 1u);
  EXPECT_EQ(sim.cameraFrames(), 0u);
  EXPECT_GT(sim.takeCameraFrame(), 0u);
  ASSERT_EQ(sim.metrics().samples().size(), 1u);
  const MetricsSample& m = sim.metrics().samples().back();
  EXPECT_DOUBLE_EQ(m.t_s, sim.time());
  EXPECT_GT(m.coverage_fraction, 0.0);
  EXPECT_NEAR(m.distance_m, sim.vehicle().state().distance_flown_m, 1e-12);
  EXPECT_EQ(sim.vehicle().state().collisions, 0u);

  sim.resetVehicle({0, 0, 5, 0}, 100.0);
  EXPECT_DOUBLE_EQ(sim.time(), 100.0);
  EXPECT_DOUBLE_EQ(sim.vehicle().state().distance_flown_m, 0.0);
}

TEST(Simulator, SummaryJsonHasEverySemantic) {
  RunSummary s;
  s.world = "w \"quoted\".yaml";
  s.semantics = {{1, "tank", "tank_1", 10.0}, {2, "pump", "pump_1", 5.0}};
  s.per_semantic[1] = {10.0, 5.0};
  s.wall_s = {{"total", 12.5}, {"waiting_for_swap_mapping", 7.25}};
  const auto js = nlohmann::json::parse(summaryJson(s));
  EXPECT_DOUBLE_EQ(js["wall_s"]["total"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(js["wall_s"]["waiting_for_swap_mapping"].get<double>(), 7.25);
  EXPECT_EQ(js["world"], "w \"quoted\".yaml");
  ASSERT_EQ(js["semantics"].size(), 2u);
  EXPECT_EQ(js["semantics"][0]["id"], 1);
  EXPECT_EQ(js["semantics"][0]["class"], "tank");
  EXPECT_DOUBLE_EQ(js["semantics"][0]["coverage_percent"].get<double>(), 50.0);
  EXPECT_EQ(js["semantics"][1]["id"], 2);
  EXPECT_DOUBLE_EQ(js["semantics"][1]["coverage_percent"].get<double>(), 0.0);
}

}  // namespace
}  // namespace swap::sim
