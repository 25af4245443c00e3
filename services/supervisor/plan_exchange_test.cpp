// The request and the path in flight, and what an answer comes to.
#include "supervisor/plan_exchange.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swap::supervisor {
namespace {

TEST(PlanExchange, OnlyTheOutstandingRequestIsAnsweredAndItExpires) {
  PlanExchange e{Params{}};
  const auto r = e.request(10, 7, Behaviour::kExploration, 0, {20, 500, 0});
  EXPECT_EQ(r.request_id, 7u);
  EXPECT_DOUBLE_EQ(r.planning_time_budget_s, Params{}.planning_time_budget_s);
  EXPECT_FALSE(e.answer(6)) << "not outstanding";
  EXPECT_TRUE(e.outstanding());
  EXPECT_FALSE(e.expired(24.9, 15));
  const auto expired = e.expired(25, 15);
  ASSERT_TRUE(expired);
  EXPECT_EQ(expired->id, 7u);
  EXPECT_FALSE(e.outstanding());
}

TEST(PlanExchange, AFoundPathFliesAndAnInvalidCostIsAFailure) {
  PlanExchange e{Params{}};
  Counters c;
  const auto r = e.request(10, 1, Behaviour::kInspection, 3, {});
  const auto request = *e.answer(r.request_id);
  PlanResult found{1, PlanStatus::kFound, 20.0, 0.5};
  EXPECT_EQ(e.judge(11, request, found, "inspection plan found", c).kind, PlanExchange::Verdict::Kind::kFly);
  ASSERT_TRUE(e.path());
  EXPECT_DOUBLE_EQ(e.path()->deadline_s, 11 + 20 * 3.0 + 30);  // cost x factor + margin
  EXPECT_EQ(c.plans_found, 1u);
  found.path_cost_s = NAN;
  const auto v = e.judge(12, request, found, "inspection plan found", c);
  EXPECT_EQ(v.kind, PlanExchange::Verdict::Kind::kFailed);
  EXPECT_EQ(v.event, "planner returned a path with an invalid cost (failure 1 of 3)");
  EXPECT_FALSE(e.mayRequest(12.5)) << "the retry delay";
  EXPECT_TRUE(e.mayRequest(13));
}

TEST(PlanExchange, NoPathEndsAHoleRoundButCountsElsewhere) {
  PlanExchange e{Params{}};
  Counters c;
  const PlanResult no_path{1, PlanStatus::kNoPath, 0, 0.1};
  EXPECT_EQ(e.judge(1, {1, Behaviour::kHoleCoverage, 2, 0}, no_path, "w", c).kind,
            PlanExchange::Verdict::Kind::kUnreachable);
  EXPECT_EQ(e.failures(), 0u);
  EXPECT_EQ(e.judge(1, {2, Behaviour::kExploration, 0, 0}, no_path, "w", c).kind, PlanExchange::Verdict::Kind::kFailed);
  EXPECT_EQ(e.failures(), 1u);
  EXPECT_EQ(e.lastFailure(), "w");
}

TEST(PlanExchange, AMapNotReadyIsRetriedUntilItLastsTooLong) {
  Params p;
  p.map_not_ready_timeout_s = 30;
  PlanExchange e{p};
  Counters c;
  const PlanResult not_ready{1, PlanStatus::kMapNotReady, 0, 0};
  const PlanExchange::Request r{1, Behaviour::kExploration, 0, 0};
  EXPECT_EQ(e.judge(10, r, not_ready, "w", c).kind, PlanExchange::Verdict::Kind::kRetry);
  EXPECT_EQ(e.judge(39, r, not_ready, "w", c).kind, PlanExchange::Verdict::Kind::kRetry);
  const auto v = e.judge(40, r, not_ready, "w", c);
  EXPECT_EQ(v.kind, PlanExchange::Verdict::Kind::kFailed);
  EXPECT_EQ(v.event, "map not ready for 30 s (failure 1 of 3)");
  EXPECT_EQ(e.judge(41, r, not_ready, "w", c).kind, PlanExchange::Verdict::Kind::kRetry) << "counted anew from 40";
  e.clear(50);
  EXPECT_EQ(e.failures(), 0u);
  EXPECT_TRUE(e.mayRequest(50));
}

}  // namespace
}  // namespace swap::supervisor
