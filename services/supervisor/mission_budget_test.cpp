// The mission's time: left, to home, to spare, and what each behaviour's timer is charged.
#include "supervisor/mission_budget.hpp"

#include <gtest/gtest.h>

namespace swap::supervisor {
namespace {

MissionState started(double at_s) {
  MissionState m;
  m.behaviour = Mode::kExploration;
  m.start_time_s = at_s;
  m.home = {0, 0, 0};
  return m;
}

TEST(MissionBudget, TheWayHomeIsTheStraightLineOrTheFresherLongerPlannerEstimate) {
  Params p;
  p.homing_speed_mps = 2;
  p.time_to_home_max_age_s = 30;
  MissionBudget b{p};
  const auto m = started(100);
  EXPECT_DOUBLE_EQ(b.missionTimeLeft(m, 150), p.mission_time_budget_s - 50);
  b.robotAt({30, 40, 0});  // 50 m away
  EXPECT_DOUBLE_EQ(b.timeToHome(m, 150), 25);
  b.plannerTimeToHome(60, 150);
  EXPECT_DOUBLE_EQ(b.timeToHome(m, 170), 60);
  EXPECT_DOUBLE_EQ(b.timeToHome(m, 181), 25) << "older than time_to_home_max_age_s";
  EXPECT_FALSE(b.returnHomeDue(m, 150));
  const double due_at = 100 + p.mission_time_budget_s - 25 - p.return_home_reserve_s;
  ASSERT_TRUE(b.returnHomeDue(m, due_at));
  EXPECT_EQ(*b.returnHomeDue(m, due_at), "time budget: 115 s left <= 25 s to home + 90 s reserve");
}

TEST(MissionBudget, OnlyTheBehaviourBeingExecutedIsCharged) {
  auto m = started(0);
  m.semantics[3].status.id = 3;
  m.active_semantic = 3;
  MissionBudget::charge(m, Mode::kExploration, 2);
  MissionBudget::charge(m, Mode::kHold, 5);
  MissionBudget::charge(m, Mode::kHoleCoverage, 1);
  MissionBudget::charge(m, Mode::kInspection, 4);
  EXPECT_DOUBLE_EQ(m.exploration_elapsed_s, 2);
  EXPECT_DOUBLE_EQ(m.semantics[3].hole_time_this_round_s, 1);
  EXPECT_DOUBLE_EQ(m.semantics[3].status.inspection_time_s, 4);
}

TEST(HomeEstimate, ThePlannersHoldsAlongItsPathElseTheRetraceRoute) {
  HomeEstimate e;
  EXPECT_DOUBLE_EQ(e.estimate(0, 100, 1), 100);
  e.planned(10, 20, /*path_cost_s=*/50);  // valid for max(30 s, 2 x 50 s)
  EXPECT_DOUBLE_EQ(e.estimate(109, 100, 1), 20);
  EXPECT_DOUBLE_EQ(e.estimate(110, 100, 1), 100);
  e.planned(200, 20, 0);  // no path: 30 s
  EXPECT_DOUBLE_EQ(e.estimate(229, 100, 1), 20);
  EXPECT_DOUBLE_EQ(e.estimate(231, 100, 1), 100);
  e.planned(300, 500, 0);
  EXPECT_DOUBLE_EQ(e.estimate(301, 100, 1), 100) << "never longer than the retrace route";
}

}  // namespace
}  // namespace swap::supervisor
