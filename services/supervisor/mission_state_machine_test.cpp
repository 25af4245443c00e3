// The supervisor's state machine, row by row: from a scripted state, one or a few inputs, and the
// mode and actions they lead to; then its timers, plan requests and timeline.
#include "mission_test_support.hpp"

namespace {

struct Row {
  const char* name;
  Start from;
  std::vector<Event> events;
  Mode expected_mode;
  std::vector<Kind> expected_actions;  // of the last event
  bool accepted = true;                // of the last event
  std::optional<Behaviour> requested = std::nullopt;  // behaviour of the last request, if one was made
  std::function<void(const Harness&)> check = nullptr;
  std::function<void(sv::Params&)> tune = nullptr;
};

auto failuresAre(std::uint32_t n) {
  return [n](const Harness& h) { EXPECT_EQ(h.m.status().consecutive_failures, n); };
}
auto phaseOfS1Is(SemanticPhase p) {
  return [p](const Harness& h) {
    const auto s = findSemantic(h.m.status(), 1);
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->phase, p) << sv::toString(s->phase) << ": " << s->last_reason;
  };
}
auto activeIs(sv::SemanticId id) {
  return [id](const Harness& h) { EXPECT_EQ(h.m.status().active_semantic, id); };
}

using K = Kind;
// One row per transition: from a scripted state, the events, the mode and actions they lead to.
const std::vector<Row> kRows = {
      // --- idle / start
      {"start_from_idle_requests_exploration", Start::kIdle, {cmd(0.1, Command::kStart)}, Mode::kExploration,
       {K::kRequestPlan}, true, Behaviour::kExploration},
      {"start_rejected_without_heartbeats", Start::kFresh, {pos(0, 0), cmd(0.1, Command::kStart)}, Mode::kIdle, {},
       false},
      {"start_rejected_without_position", Start::kFresh,
       {hb(0, Service::kPlanner, Liveness::kAlive), hb(0, Service::kMapping, Liveness::kAlive),
        hb(0, Service::kVehicle, Liveness::kAlive), cmd(0.1, Command::kStart)},
       Mode::kIdle, {}, false},
      {"start_rejected_with_one_service_lost", Start::kIdle,
       {hb(0.1, Service::kMapping, Liveness::kLost), cmd(0.2, Command::kStart)}, Mode::kIdle, {}, false},
      {"pause_rejected_in_idle", Start::kIdle, {cmd(0.1, Command::kPause)}, Mode::kIdle, {}, false},
      {"resume_rejected_in_idle", Start::kIdle, {cmd(0.1, Command::kResume)}, Mode::kIdle, {}, false},
      {"abort_rejected_in_idle", Start::kIdle, {cmd(0.1, Command::kAbort)}, Mode::kIdle, {}, false},
      {"return_home_rejected_in_idle", Start::kIdle, {cmd(0.1, Command::kReturnHome)}, Mode::kIdle, {}, false},
      {"start_twice_rejected", Start::kExplorePlanning, {cmd(0.5, Command::kStart)}, Mode::kExploration, {}, false},

      // --- exploration, waiting for the planner
      {"exploration_found_sends_path", Start::kExplorePlanning, {plan(1, PlanStatus::kFound)}, Mode::kExploration,
       {K::kSendPath}},
      {"exploration_no_path_is_a_failure", Start::kExplorePlanning, {plan(1, PlanStatus::kNoPath)},
       Mode::kExploration, {}, true, std::nullopt, failuresAre(1)},
      {"exploration_no_path_retries_after_delay", Start::kExplorePlanning,
       {plan(1, PlanStatus::kNoPath), tick(1.9)}, Mode::kExploration, {}},
      {"exploration_no_path_retry_request", Start::kExplorePlanning, {plan(1, PlanStatus::kNoPath), tick(2.0)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration, failuresAre(1)},
      {"exploration_planner_timeout_is_a_failure", Start::kExplorePlanning, {tick(4.9), tick(5.0)},
       Mode::kExploration, {}, true, std::nullopt,
       [](const Harness& h) {
         EXPECT_EQ(h.m.status().counters.planner_timeouts, 1u);
         EXPECT_EQ(h.m.status().consecutive_failures, 1u);
         EXPECT_FALSE(h.m.status().plan_outstanding);
       }},
      {"exploration_replans_after_planner_timeout", Start::kExplorePlanning, {tick(5.0), tick(6.0)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration},
      {"late_result_after_timeout_is_stale", Start::kExplorePlanning, {tick(5.0), plan(5.5, PlanStatus::kFound)},
       Mode::kExploration, {}, false},
      {"exploration_gives_up_after_three_failures_and_returns_home", Start::kExplorePlanning,
       {plan(1, PlanStatus::kNoPath), tick(2), plan(2.5, PlanStatus::kTimedOut), tick(3.5),
        plan(4, PlanStatus::kInvalid)},
       Mode::kReturnHome, {K::kRequestPlan}, true, Behaviour::kReturnHome},
      {"exploration_gives_up_after_three_timeouts_into_pending_hole_coverage", Start::kExplorePlanning,
       {sem(0.5, 1, kS1, 2), tick(5), tick(6), tick(11), tick(12), tick(17)}, Mode::kHoleCoverage,
       {K::kRequestPlan}, true, Behaviour::kHoleCoverage, activeIs(1)},
      {"exploration_no_gain_nothing_pending_returns_home", Start::kExplorePlanning, {plan(1, PlanStatus::kNoGain)},
       Mode::kReturnHome, {K::kRequestPlan}, true, Behaviour::kReturnHome},
      {"exploration_no_gain_with_holes_pending_goes_hole_coverage", Start::kExplorePlanning,
       {sem(0.5, 1, kS1, 2), plan(1, PlanStatus::kNoGain)}, Mode::kHoleCoverage, {K::kRequestPlan}, true,
       Behaviour::kHoleCoverage, activeIs(1)},
      {"exploration_no_gain_with_inspection_pending_goes_inspection", Start::kExplorePlanning,
       {sem(0.5, 1, kS1, 0), plan(1, PlanStatus::kNoGain)}, Mode::kInspection, {K::kRequestPlan}, true,
       Behaviour::kInspection, activeIs(1)},
      {"exploration_no_gain_tiny_semantic_is_not_worth_it", Start::kExplorePlanning,
       {sem(0.5, 1, kS1, 2, 0.1, 5), plan(1, PlanStatus::kNoGain)}, Mode::kReturnHome, {K::kRequestPlan}, true,
       Behaviour::kReturnHome},
      {"exploration_map_not_ready_retries_without_failure", Start::kExplorePlanning,
       {plan(1, PlanStatus::kMapNotReady)}, Mode::kExploration, {}, true, std::nullopt, failuresAre(0)},
      {"exploration_map_not_ready_retry_request", Start::kExplorePlanning,
       {plan(1, PlanStatus::kMapNotReady), tick(2)}, Mode::kExploration, {K::kRequestPlan}, true,
       Behaviour::kExploration},
      {"exploration_map_not_ready_too_long_is_a_failure", Start::kExplorePlanning,
       {plan(1, PlanStatus::kMapNotReady), tick(2), plan(2.5, PlanStatus::kMapNotReady), tick(3.5),
        plan(11, PlanStatus::kMapNotReady)},
       Mode::kExploration, {}, true, std::nullopt, failuresAre(1)},
      {"exploration_result_with_unknown_id_rejected", Start::kExplorePlanning, {planId(1, 99)}, Mode::kExploration,
       {}, false},
      {"exploration_found_with_nan_cost_is_a_failure", Start::kExplorePlanning,
       {plan(1, PlanStatus::kFound, std::numeric_limits<double>::quiet_NaN())}, Mode::kExploration, {}, true,
       std::nullopt, failuresAre(1)},

      // --- exploration, flying
      {"exploration_arrived_before_te_replans_exploration", Start::kExploreFlying, {path(6)}, Mode::kExploration,
       {K::kRequestPlan}, true, Behaviour::kExploration},
      {"te_elapsing_mid_path_does_not_switch", Start::kExploreFlying, {sem(3, 1, kS1, 2), tick(21)},
       Mode::kExploration, {}},
      {"te_elapsed_switch_happens_when_segment_arrives", Start::kExploreFlying, {sem(3, 1, kS1, 2), path(21)},
       Mode::kHoleCoverage, {K::kRequestPlan}, true, Behaviour::kHoleCoverage,
       [](const Harness& h) {
         EXPECT_EQ(h.last_plan.semantic, 1);
         EXPECT_DOUBLE_EQ(h.last_plan.behaviour_time_left_s, 30.0);  // full T_hc
       }},
      {"te_elapsed_nothing_pending_keeps_exploring", Start::kExploreFlying, {path(21)}, Mode::kExploration,
       {K::kRequestPlan}, true, Behaviour::kExploration},
      {"exploration_path_rejected_is_a_failure", Start::kExploreFlying, {path(2, PathProgress::kRejected)},
       Mode::kExploration, {}, true, std::nullopt, failuresAre(1)},
      {"exploration_replans_after_rejection", Start::kExploreFlying, {path(2, PathProgress::kRejected), tick(3)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration},
      {"exploration_path_watchdog_holds", Start::kExploreFlying, {tick(25.9), tick(26)}, Mode::kExploration,
       {K::kHold}, true, std::nullopt,
       [](const Harness& h) {
         EXPECT_EQ(h.m.status().counters.path_timeouts, 1u);
         EXPECT_EQ(h.m.status().consecutive_failures, 1u);
       }},
      {"arrival_with_unknown_path_id_rejected", Start::kExploreFlying, {pathId(2, 77)}, Mode::kExploration, {},
       false},
      {"pause_while_flying_holds", Start::kExploreFlying, {cmd(2, Command::kPause)}, Mode::kPaused, {K::kHold}},
      {"planner_lost_while_flying_holds", Start::kExploreFlying, {hb(2, Service::kPlanner, Liveness::kLost)},
       Mode::kHold, {K::kHold}},
      {"vehicle_lost_while_flying_holds", Start::kExploreFlying, {hb(2, Service::kVehicle, Liveness::kLost)},
       Mode::kHold, {K::kHold}},
      {"return_home_command_while_flying", Start::kExploreFlying, {cmd(2, Command::kReturnHome)}, Mode::kReturnHome,
       {K::kHold, K::kRequestPlan}, true, Behaviour::kReturnHome},
      {"abort_while_flying", Start::kExploreFlying, {cmd(2, Command::kAbort)}, Mode::kAborted,
       {K::kHold, K::kMissionAborted}},
      {"budget_not_yet_reached", Start::kExploreFlying, {tick(27.9)}, Mode::kExploration, {}, true, std::nullopt,
       nullptr, [](sv::Params& p) {
         p.mission_time_budget_s = 60.0;  // trigger at left <= 2 m / 1 m/s + 30 s, i.e. t >= 28
         p.path_timeout_margin_s = 100.0;
       }},
      {"budget_reached_returns_home_mid_path", Start::kExploreFlying, {tick(28)}, Mode::kReturnHome,
       {K::kHold, K::kRequestPlan}, true, Behaviour::kReturnHome,
       [](const Harness& h) { EXPECT_NE(h.m.status().end_reason.find("time budget"), std::string::npos); },
       [](sv::Params& p) {
         p.mission_time_budget_s = 60.0;
         p.path_timeout_margin_s = 100.0;
       }},
      {"planner_time_to_home_estimate_triggers_return_home", Start::kExploreFlying, {tth(2, 980)},
       Mode::kReturnHome, {K::kHold, K::kRequestPlan}, true, Behaviour::kReturnHome},
      {"stale_time_to_home_estimate_is_ignored", Start::kExplorePlanning,
       {plan(0.5, PlanStatus::kFound, 200.0), tth(1, 960), tick(40)}, Mode::kExploration, {}, true, std::nullopt,
       nullptr, [](sv::Params& p) { p.time_to_home_max_age_s = 30.0; }},

      // --- hole coverage
      {"hole_no_path_ends_semantic_and_goes_inspection", Start::kHolePlanning, {plan(22, PlanStatus::kNoPath)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection, phaseOfS1Is(SemanticPhase::kInspection)},
      {"hole_no_gain_ends_semantic_and_goes_inspection", Start::kHolePlanning, {plan(22, PlanStatus::kNoGain)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection},
      {"hole_timed_out_is_a_failure", Start::kHolePlanning, {plan(22, PlanStatus::kTimedOut)}, Mode::kHoleCoverage,
       {}, true, std::nullopt, failuresAre(1)},
      {"hole_gives_up_after_three_failures", Start::kHolePlanning,
       {plan(22, PlanStatus::kTimedOut), tick(23), plan(24, PlanStatus::kTimedOut), tick(25), tick(30)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection},
      {"hole_arrived_with_holes_left_continues", Start::kHoleFlying, {path(27)}, Mode::kHoleCoverage,
       {K::kRequestPlan}, true, Behaviour::kHoleCoverage, phaseOfS1Is(SemanticPhase::kHoleCoverage)},
      {"hole_arrived_no_holes_left_goes_inspection", Start::kHoleFlying, {sem(25, 1, kS1, 0), path(27)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection},
      {"hole_tc_spent_goes_inspection_after_segment", Start::kHolePlanning,
       {plan(22, PlanStatus::kFound, 20.0), tick(51.5), path(52)}, Mode::kInspection, {K::kRequestPlan}, true,
       Behaviour::kInspection,
       [](const Harness& h) {
         const auto s = findSemantic(h.m.status(), 1);
         ASSERT_TRUE(s.has_value());
         EXPECT_NEAR(s->hole_coverage_time_s, 31.0, 1e-9);
         EXPECT_NE(s->last_reason.find("inspection"), std::string::npos);
       }},
      {"hole_path_rejected_is_a_failure", Start::kHoleFlying, {path(23, PathProgress::kRejected)},
       Mode::kHoleCoverage, {}, true, std::nullopt, failuresAre(1)},
      {"hole_next_semantic_with_holes_before_inspection", Start::kHolePlanning,
       {sem(21.5, 2, kS2, 3), plan(22, PlanStatus::kNoGain)}, Mode::kHoleCoverage, {K::kRequestPlan}, true,
       Behaviour::kHoleCoverage, activeIs(2)},

      // --- inspection
      {"inspection_no_gain_marks_inspected_and_explores", Start::kInspectionPlanning,
       {plan(22, PlanStatus::kNoGain)}, Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration,
       phaseOfS1Is(SemanticPhase::kInspected)},
      {"inspection_no_path_is_a_failure", Start::kInspectionPlanning, {plan(22, PlanStatus::kNoPath)},
       Mode::kInspection, {}, true, std::nullopt, failuresAre(1)},
      {"inspection_defers_after_three_failures", Start::kInspectionPlanning,
       {plan(22, PlanStatus::kNoPath), tick(23), plan(24, PlanStatus::kNoPath), tick(25),
        plan(26, PlanStatus::kNoPath)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection,
       phaseOfS1Is(SemanticPhase::kInspection)},  // the only semantic: retried at once
      {"inspection_gives_up_after_three_more_failures", Start::kInspectionPlanning,
       {plan(22, PlanStatus::kNoPath), tick(23), plan(24, PlanStatus::kNoPath), tick(25),
        plan(26, PlanStatus::kNoPath), plan(27, PlanStatus::kNoPath), tick(28), plan(29, PlanStatus::kNoPath),
        tick(30), plan(31, PlanStatus::kNoPath)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration,
       phaseOfS1Is(SemanticPhase::kInspected)},
      {"inspection_tour_flown_marks_inspected", Start::kInspectionFlying, {path(32)}, Mode::kExploration,
       {K::kRequestPlan}, true, Behaviour::kExploration, phaseOfS1Is(SemanticPhase::kInspected)},
      {"new_semantic_with_holes_waits_for_tour", Start::kInspectionFlying, {sem(25, 2, kS2, 3)}, Mode::kInspection,
       {}},
      {"new_semantic_with_holes_interrupts_after_tour", Start::kInspectionFlying, {sem(25, 2, kS2, 3), path(32)},
       Mode::kHoleCoverage, {K::kRequestPlan}, true, Behaviour::kHoleCoverage, activeIs(2)},
      {"new_semantic_without_holes_inspected_next", Start::kInspectionFlying, {sem(25, 2, kS2, 0), path(32)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection, activeIs(2)},
      {"inspection_path_rejected_is_a_failure", Start::kInspectionFlying, {path(23, PathProgress::kRejected)},
       Mode::kInspection, {}, true, std::nullopt, failuresAre(1)},

      // --- pause
      {"resume_replans_current_behaviour", Start::kPaused, {cmd(5, Command::kResume)}, Mode::kExploration,
       {K::kRequestPlan}, true, Behaviour::kExploration},
      {"pause_twice_rejected", Start::kPaused, {cmd(3, Command::kPause)}, Mode::kPaused, {}, false},
      // --- the vehicle leaves swap's control: a pause only an operator ends
      {"vehicle_suspended_while_flying_pauses", Start::kExploreFlying, {suspended(2)}, Mode::kPaused, {K::kHold}},
      {"vehicle_suspended_then_resume_replans", Start::kExploreFlying, {suspended(2), cmd(5, Command::kResume)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration},
      {"vehicle_suspended_before_start_is_ignored", Start::kIdle, {suspended(0.1)}, Mode::kIdle, {}},
      {"vehicle_suspended_when_done_is_ignored", Start::kDone, {suspended(50)}, Mode::kDone, {}},
      {"vehicle_suspended_while_returning_pauses", Start::kReturnHomeFlying, {suspended(3)}, Mode::kPaused, {K::kHold}},
      {"abort_while_paused", Start::kPaused, {cmd(3, Command::kAbort)}, Mode::kAborted,
       {K::kHold, K::kMissionAborted}},
      {"return_home_while_paused", Start::kPaused, {cmd(3, Command::kReturnHome)}, Mode::kReturnHome,
       {K::kRequestPlan}, true, Behaviour::kReturnHome},
      {"heartbeat_timeout_while_paused_returns_home", Start::kPaused,
       {hb(3, Service::kPlanner, Liveness::kLost), tick(13)}, Mode::kReturnHome, {K::kRetraceHome}},
      {"budget_overrides_pause", Start::kPaused, {tick(28)}, Mode::kReturnHome, {K::kRequestPlan}, true,
       Behaviour::kReturnHome, nullptr, [](sv::Params& p) { p.mission_time_budget_s = 60.0; }},

      // --- hold (heartbeats)
      {"heartbeat_back_within_timeout_resumes", Start::kHold, {hb(5, Service::kPlanner, Liveness::kAlive)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration},
      {"hold_before_timeout_stays", Start::kHold, {tick(11.9)}, Mode::kHold, {}},
      {"hold_timeout_with_planner_lost_retraces_home", Start::kHold, {tick(12)}, Mode::kReturnHome,
       {K::kRetraceHome}},
      {"hold_timeout_with_vehicle_lost_plans_home", Start::kExploreFlying,
       {hb(2, Service::kVehicle, Liveness::kLost), tick(12)}, Mode::kReturnHome, {K::kRequestPlan}, true,
       Behaviour::kReturnHome},
      {"pause_in_hold_then_resume_is_still_hold", Start::kHold, {cmd(3, Command::kPause), cmd(4, Command::kResume)},
       Mode::kHold, {}},
      {"resume_in_hold_rejected", Start::kHold, {cmd(3, Command::kResume)}, Mode::kHold, {}, false},
      {"second_service_lost_keeps_hold_until_both_back", Start::kHold,
       {hb(3, Service::kMapping, Liveness::kLost), hb(4, Service::kPlanner, Liveness::kAlive)}, Mode::kHold, {}},
      {"result_arriving_in_hold_is_discarded", Start::kExplorePlanning,
       {hb(0.5, Service::kMapping, Liveness::kLost), plan(1, PlanStatus::kFound)}, Mode::kHold, {}, true,
       std::nullopt, [](const Harness& h) { EXPECT_EQ(h.m.status().counters.discarded_results, 1u); }},

      // --- return home
      {"return_home_found_sends_path", Start::kReturnHomePlanning, {plan(3, PlanStatus::kFound)},
       Mode::kReturnHome, {K::kSendPath}},
      {"return_home_no_gain_is_done", Start::kReturnHomePlanning, {plan(3, PlanStatus::kNoGain)}, Mode::kDone,
       {K::kMissionDone}},
      {"return_home_planning_fails_three_times_then_retraces", Start::kReturnHomePlanning,
       {plan(3, PlanStatus::kNoPath), tick(4), plan(4.5, PlanStatus::kNoPath), tick(5.5),
        plan(6, PlanStatus::kNoPath)},
       Mode::kReturnHome, {K::kRetraceHome}},
      {"return_home_planner_timeout_is_a_failure", Start::kReturnHomePlanning, {tick(7)}, Mode::kReturnHome, {},
       true, std::nullopt, failuresAre(1)},
      {"return_home_arrived_is_done", Start::kReturnHomeFlying, {path(5)}, Mode::kDone, {K::kMissionDone}},
      {"return_home_ignores_planner_loss_while_flying", Start::kReturnHomeFlying,
       {hb(4, Service::kPlanner, Liveness::kLost)}, Mode::kReturnHome, {}},
      {"return_home_path_rejected_is_a_failure", Start::kReturnHomeFlying, {path(4, PathProgress::kRejected)},
       Mode::kReturnHome, {}, true, std::nullopt, failuresAre(1)},
      {"return_home_replans_after_rejection", Start::kReturnHomeFlying,
       {path(4, PathProgress::kRejected), tick(5)}, Mode::kReturnHome, {K::kRequestPlan}, true,
       Behaviour::kReturnHome},
      {"return_home_twice_rejected", Start::kReturnHomeFlying, {cmd(4, Command::kReturnHome)}, Mode::kReturnHome,
       {}, false},
      {"pause_in_return_home_then_resume_replans", Start::kReturnHomeFlying,
       {cmd(4, Command::kPause), cmd(5, Command::kResume)}, Mode::kReturnHome, {K::kRequestPlan}, true,
       Behaviour::kReturnHome},
      {"reaching_home_while_planning_is_done", Start::kReturnHomePlanning, {pos(3, 0.1)}, Mode::kDone,
       {K::kMissionDone}},
      {"retrace_arrived_is_done", Start::kHold, {tick(12), path(20)}, Mode::kDone, {K::kMissionDone}},
      {"retrace_rejected_three_times_aborts", Start::kHold,
       {tick(12), path(13, PathProgress::kRejected), tick(14), path(15, PathProgress::kRejected), tick(16),
        path(17, PathProgress::kRejected)},
       Mode::kAborted, {K::kHold, K::kMissionAborted}},

      // --- terminal states and bad input
      {"start_after_done_rejected", Start::kDone, {cmd(6, Command::kStart)}, Mode::kDone, {}, false},
      {"pause_after_done_rejected", Start::kDone, {cmd(6, Command::kPause)}, Mode::kDone, {}, false},
      {"resume_after_abort_rejected", Start::kAborted, {cmd(3, Command::kResume)}, Mode::kAborted, {}, false},
      {"abort_after_abort_rejected", Start::kAborted, {cmd(3, Command::kAbort)}, Mode::kAborted, {}, false},
      {"events_after_abort_produce_nothing", Start::kAborted, {plan(3, PlanStatus::kFound), tick(100)},
       Mode::kAborted, {}},
      {"nan_time_rejected", Start::kExploreFlying, {tick(std::numeric_limits<double>::quiet_NaN())},
       Mode::kExploration, {}, false},
      {"time_going_backwards_rejected", Start::kExploreFlying, {tick(0.5)}, Mode::kExploration, {}, false},
      {"semantic_id_zero_rejected", Start::kExploreFlying, {sem(2, 0, kS1, 1)}, Mode::kExploration, {}, false},
      {"semantic_share_out_of_range_rejected", Start::kExploreFlying, {sem(2, 1, kS1, 1, 1.5)}, Mode::kExploration,
       {}, false},
      {"semantic_nan_centroid_rejected", Start::kExploreFlying,
       {sem(2, 1, {std::numeric_limits<double>::quiet_NaN(), 0, 0}, 1)}, Mode::kExploration, {}, false},
      {"position_inf_rejected", Start::kExploreFlying, {pos(2, std::numeric_limits<double>::infinity())},
       Mode::kExploration, {}, false},
      {"negative_time_to_home_rejected", Start::kExploreFlying, {tth(2, -1)}, Mode::kExploration, {}, false},
};

// Rows print as their names in failure messages.
void PrintTo(const Row& row, std::ostream* os) { *os << row.name; }


class TransitionTable : public ::testing::TestWithParam<Row> {};

TEST_P(TransitionTable, Row) {
  const Row& row = GetParam();
  sv::Params params = testParams();
  if (row.tune) row.tune(params);
  Harness h(params);
  h.applyAll(script(row.from));
  ASSERT_FALSE(row.events.empty());
  h.applyAll(row.events);
  EXPECT_EQ(h.m.mode(), row.expected_mode) << "got " << sv::toString(h.m.mode());
  EXPECT_EQ(kinds(h.last), row.expected_actions) << "got " << describe(kinds(h.last));
  EXPECT_EQ(h.last.accepted, row.accepted) << h.last.rejection;
  if (!row.accepted) {
    EXPECT_FALSE(h.last.rejection.empty());
  }
  if (row.requested) {
    bool found = false;
    for (const auto& a : h.last.actions) {
      if (a.kind == Kind::kRequestPlan) {
        EXPECT_EQ(a.plan.behaviour, *row.requested) << sv::toString(a.plan.behaviour);
        EXPECT_DOUBLE_EQ(a.plan.planning_time_budget_s, params.planning_time_budget_s);
        found = true;
      }
    }
    EXPECT_TRUE(found);
  }
  if (row.check) row.check(h);
}

INSTANTIATE_TEST_SUITE_P(Supervisor, TransitionTable, ::testing::ValuesIn(kRows),
                         [](const ::testing::TestParamInfo<Row>& row_info) { return std::string(row_info.param.name); });

// The scripted starting states themselves are what their names say.
TEST(StartStates, AreWhatTheySay) {
  const std::vector<std::pair<Start, Mode>> expected = {
      {Start::kIdle, Mode::kIdle},
      {Start::kExplorePlanning, Mode::kExploration},
      {Start::kExploreFlying, Mode::kExploration},
      {Start::kHolePlanning, Mode::kHoleCoverage},
      {Start::kHoleFlying, Mode::kHoleCoverage},
      {Start::kInspectionPlanning, Mode::kInspection},
      {Start::kInspectionFlying, Mode::kInspection},
      {Start::kPaused, Mode::kPaused},
      {Start::kHold, Mode::kHold},
      {Start::kReturnHomePlanning, Mode::kReturnHome},
      {Start::kReturnHomeFlying, Mode::kReturnHome},
      {Start::kDone, Mode::kDone},
      {Start::kAborted, Mode::kAborted},
  };
  for (const auto& [start, mode] : expected) {
    Harness h;
    h.applyAll(script(start));
    EXPECT_EQ(h.m.mode(), mode) << static_cast<int>(start);
    const auto s = h.m.status();
    const bool planning = start == Start::kExplorePlanning || start == Start::kHolePlanning ||
                          start == Start::kInspectionPlanning || start == Start::kReturnHomePlanning;
    const bool flying = start == Start::kExploreFlying || start == Start::kHoleFlying ||
                        start == Start::kInspectionFlying || start == Start::kReturnHomeFlying;
    EXPECT_EQ(s.plan_outstanding, planning) << static_cast<int>(start);
    EXPECT_EQ(s.path_active, flying) << static_cast<int>(start);
  }
}

TEST(Params, DefaultsAreValid) { EXPECT_NO_THROW(sv::Params{}.validate()); }

TEST(Params, BadValuesNameTheField) {
  struct Bad {
    const char* field;
    std::function<void(sv::Params&)> spoil;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Bad> bad = {
      {"exploration_time_s", [](sv::Params& p) { p.exploration_time_s = -1; }},
      {"hole_coverage_time_s", [](sv::Params& p) { p.hole_coverage_time_s = 0; }},
      {"mission_time_budget_s", [nan](sv::Params& p) { p.mission_time_budget_s = nan; }},
      {"return_home_reserve_s", [](sv::Params& p) { p.return_home_reserve_s = -5; }},
      {"homing_speed_mps", [](sv::Params& p) { p.homing_speed_mps = 0; }},
      {"hold_timeout_s", [](sv::Params& p) { p.hold_timeout_s = std::numeric_limits<double>::infinity(); }},
      {"planner_timeout_s", [](sv::Params& p) { p.planner_timeout_s = 0; }},
      {"planning_time_budget_s", [](sv::Params& p) { p.planning_time_budget_s = p.planner_timeout_s; }},
      {"max_consecutive_failures", [](sv::Params& p) { p.max_consecutive_failures = 0; }},
      {"path_timeout_factor", [](sv::Params& p) { p.path_timeout_factor = 0.5; }},
      {"inspected_share_complete", [](sv::Params& p) { p.inspected_share_complete = 1.5; }},
      {"reopen_face_growth", [nan](sv::Params& p) { p.reopen_face_growth = nan; }},
      {"max_timeline_entries", [](sv::Params& p) { p.max_timeline_entries = 0; }},
      {"mesh_wait_s", [](sv::Params& p) { p.mesh_wait_s = -1; }},
  };
  for (const Bad& b : bad) {
    sv::Params p;
    b.spoil(p);
    try {
      p.validate();
      ADD_FAILURE() << b.field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(b.field), std::string::npos) << e.what();
    }
    EXPECT_THROW(sv::MissionStateMachine{p}, std::invalid_argument) << b.field;
  }
}

TEST(Timers, PauseFreezesExplorationTimer) {
  Harness h;
  h.applyAll(script(Start::kExploreFlying));
  h.apply(tick(10));
  EXPECT_DOUBLE_EQ(h.m.status().behaviour_time_left_s, 10.0);
  h.apply(cmd(10, Command::kPause));
  h.apply(tick(400));
  EXPECT_EQ(h.m.mode(), Mode::kPaused);
  EXPECT_DOUBLE_EQ(h.m.status().behaviour_time_left_s, 10.0);
  EXPECT_DOUBLE_EQ(h.m.status().mission_time_s, 400.0);  // the mission clock keeps running
  h.apply(cmd(400, Command::kResume));
  h.apply(tick(405));
  EXPECT_DOUBLE_EQ(h.m.status().behaviour_time_left_s, 5.0);
}

TEST(Timers, PauseFreezesHoleCoverageTimerOfTheSemantic) {
  Harness h;
  h.applyAll(script(Start::kHoleFlying));  // hole coverage of S1 since t = 21
  h.apply(cmd(26, Command::kPause));
  h.apply(tick(300));
  h.apply(cmd(300, Command::kResume));
  h.apply(tick(304));
  const auto s = findSemantic(h.m.status(), 1);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->hole_coverage_time_s, 9.0, 1e-9);  // 21..26 and 300..304
  EXPECT_NEAR(h.m.status().behaviour_time_left_s, 21.0, 1e-9);
}

TEST(Timers, HoldFreezesTimersAndRecoveryResumes) {
  Harness h;
  h.applyAll(script(Start::kExploreFlying));
  h.apply(hb(4, Service::kMapping, Liveness::kLost));
  EXPECT_EQ(h.m.mode(), Mode::kHold);
  h.apply(tick(12));
  EXPECT_DOUBLE_EQ(h.m.status().behaviour_time_left_s, 16.0);
  h.apply(hb(13.5, Service::kMapping, Liveness::kAlive));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  EXPECT_EQ(kinds(h.last), (std::vector<Kind>{Kind::kRequestPlan}));
  const auto& tl = h.m.timeline();
  ASSERT_GE(tl.size(), 3u);
  EXPECT_EQ(tl[tl.size() - 2].mode, Mode::kHold);
  EXPECT_DOUBLE_EQ(tl[tl.size() - 2].time_s, 4.0);
  EXPECT_NE(tl[tl.size() - 2].reason.find("mapping"), std::string::npos);
  EXPECT_EQ(tl.back().mode, Mode::kExploration);
  EXPECT_DOUBLE_EQ(tl.back().time_s, 13.5);
}

TEST(Timers, HoldTimeoutCountsFromTheLossNotFromTheLastCall) {
  Harness h;
  h.applyAll(script(Start::kExploreFlying));
  h.apply(hb(3, Service::kVehicle, Liveness::kLost));
  h.apply(tick(100));  // one late tick, long after the timeout
  EXPECT_EQ(h.m.mode(), Mode::kReturnHome);
  ASSERT_FALSE(h.m.timeline().empty());
  EXPECT_NE(h.m.timeline().back().reason.find("vehicle heartbeat lost"), std::string::npos);
}

TEST(PlanRequests, OnlyOneOutstandingWhenSwitchingToReturnHome) {
  Harness h;
  h.applyAll(script(Start::kExplorePlanning));
  const std::uint64_t exploration_request = h.last_request;
  h.apply(cmd(1, Command::kReturnHome));
  EXPECT_EQ(h.m.mode(), Mode::kReturnHome);
  EXPECT_TRUE(kinds(h.last).empty());  // waits for the outstanding exploration request
  h.apply(plan(2, PlanStatus::kFound));  // its answer is discarded ...
  EXPECT_EQ(kinds(h.last), (std::vector<Kind>{Kind::kRequestPlan}));  // ... and return home is planned
  EXPECT_EQ(h.last_plan.behaviour, Behaviour::kReturnHome);
  EXPECT_NE(h.last_request, exploration_request);
  EXPECT_EQ(h.m.status().counters.discarded_results, 1u);
}

TEST(PlanRequests, ReturnHomeDoesNotWaitLongerThanThePlannerTimeout) {
  Harness h;
  h.applyAll(script(Start::kExplorePlanning));  // request sent at t = 0
  h.apply(cmd(1, Command::kReturnHome));
  h.apply(tick(4.9));
  EXPECT_TRUE(kinds(h.last).empty());
  h.apply(tick(5.0));
  EXPECT_EQ(kinds(h.last), (std::vector<Kind>{Kind::kRequestPlan}));
  EXPECT_EQ(h.m.status().consecutive_failures, 0u);  // the superseded timeout is not a failure
}

TEST(PlanRequests, CarryBudgets) {
  Harness h;
  h.applyAll(script(Start::kExploreFlying));
  h.apply(path(6));
  EXPECT_DOUBLE_EQ(h.last_plan.behaviour_time_left_s, 14.0);
  EXPECT_DOUBLE_EQ(h.last_plan.mission_time_left_s, 994.0);
  EXPECT_EQ(h.last_plan.semantic, 0);
}

TEST(Timeline, RecordsEveryModeChangeWithReasons) {
  Harness h;
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(path(32));
  const auto& tl = h.m.timeline();
  ASSERT_EQ(tl.size(), 3u);
  EXPECT_EQ(tl[0].mode, Mode::kExploration);
  EXPECT_DOUBLE_EQ(tl[0].time_s, 0.0);
  EXPECT_EQ(tl[1].mode, Mode::kInspection);
  EXPECT_EQ(tl[1].semantic, 1);
  EXPECT_DOUBLE_EQ(tl[1].time_s, 21.0);
  EXPECT_NE(tl[1].reason.find("T_e"), std::string::npos);
  EXPECT_EQ(tl[2].mode, Mode::kExploration);
  EXPECT_NE(tl[2].reason.find("tour flown"), std::string::npos);
}

TEST(Timeline, IsBounded) {
  sv::Params p = testParams();
  p.max_timeline_entries = 4;
  Harness h(p);
  h.applyAll(script(Start::kExploreFlying));
  double t = 2;
  for (int i = 0; i < 10; ++i) {
    h.apply(cmd(t += 1, Command::kPause));
    h.apply(cmd(t += 1, Command::kResume));
  }
  EXPECT_EQ(h.m.timeline().size(), 4u);
  EXPECT_EQ(h.m.status().counters.dropped_timeline_entries, 17u);  // 1 + 20 changes, 4 kept
}

// --------------------------------------------------------------------------------------------
// A fake world: a planner that answers after a compute delay, a vehicle that flies at constant
// speed and a mesher that reveals semantics as exploration proceeds and fills holes / inspected
// shares as hole-coverage and inspection paths are flown. Optional faults make it hostile.

}  // namespace
