// The one liveness table: beats by wall time in, liveness changes out, losses dated in mission time.
#include "supervisor/service_watch.hpp"

#include <gtest/gtest.h>

namespace swap::supervisor {
namespace {

TEST(ServiceWatch, BeatsWithinTheTimeoutAreAliveFirstSeenThenLostAndBack) {
  ServiceWatch w;
  EXPECT_TRUE(w.anyLost());
  EXPECT_TRUE(w.refresh(100, 2).empty()) << "never beat: lost, no change";
  w.beat(Service::kPlanner, 100.5);
  auto changes = w.refresh(101, 2);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].service, Service::kPlanner);
  EXPECT_EQ(changes[0].liveness, Liveness::kAlive);
  EXPECT_TRUE(changes[0].first);
  EXPECT_TRUE(w.apply(changes[0], 50));
  EXPECT_FALSE(w.lost(Service::kPlanner));
  EXPECT_TRUE(w.refresh(102.4, 2).empty());
  changes = w.refresh(102.5, 2);  // 2 s since the last beat
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].liveness, Liveness::kLost);
  w.apply(changes[0], 60);
  // The mapping never beat: lost since 0. The planner, lost at 60, comes first by order at 70.
  EXPECT_EQ(w.lostLongerThan(69.9, 10), Service::kMapping);
  EXPECT_EQ(w.lostLongerThan(70, 10), Service::kPlanner);
  w.beat(Service::kPlanner, 103);
  changes = w.refresh(103, 2);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_FALSE(changes[0].first) << "back, not seen for the first time";
}

TEST(ServiceWatch, AStoppingServiceIsLostAtOnceAndARestoreLosesEveryone) {
  ServiceWatch w;
  for (auto s : {Service::kPlanner, Service::kMapping, Service::kVehicle}) {
    w.beat(s, 10);
    for (const auto& c : w.refresh(10, 2)) w.apply(c, 0);
  }
  EXPECT_FALSE(w.anyLost());
  w.stopping(Service::kMapping);
  const auto changes = w.refresh(10.1, 2);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].service, Service::kMapping);
  w.loseAll(30);
  EXPECT_EQ(w.alive(), (std::array<bool, kServiceCount>{false, false, false}));
  EXPECT_FALSE(w.lostLongerThan(39, 10));
}

}  // namespace
}  // namespace swap::supervisor
