// Which semantic the mission serves and for how long, through the state machine: hole coverage
// and inspection order, tours and their passes, residual and final sweeps, the wait for meshes.
#include "mission_test_support.hpp"

namespace {

TEST(Semantics, ClosestFirstForHolesThenForInspection) {
  Harness h;
  h.applyAll(script(Start::kExplorePlanning));
  h.apply(sem(0.2, 1, {30, 0, 0}, 1));
  h.apply(sem(0.2, 2, {5, 0, 0}, 1));
  h.apply(sem(0.2, 3, {12, 0, 0}, 0));
  h.apply(sem(0.2, 4, {3, 0, 0}, 0));
  h.apply(plan(1, PlanStatus::kNoGain));  // robot at (2,0,0)
  std::vector<std::pair<Mode, sv::SemanticId>> order;
  for (int i = 0; i < 6 && h.m.mode() != Mode::kExploration; ++i) {
    order.emplace_back(h.m.mode(), h.m.status().active_semantic);
    h.apply(plan(2.0 + i, PlanStatus::kNoGain));
  }
  const std::vector<std::pair<Mode, sv::SemanticId>> expected = {
      {Mode::kHoleCoverage, 2}, {Mode::kHoleCoverage, 1}, {Mode::kInspection, 4},
      {Mode::kInspection, 2},   {Mode::kInspection, 3},   {Mode::kInspection, 1}};
  EXPECT_EQ(order, expected);
  for (const auto& s : h.m.status().semantics) EXPECT_EQ(s.phase, SemanticPhase::kInspected) << s.id;
}

TEST(Semantics, InspectedShareReachedWithoutTourIsSettled) {
  Harness h;
  h.applyAll(script(Start::kExploreFlying));
  h.apply(sem(2, 1, kS1, 0, 0.99));
  const auto s = findSemantic(h.m.status(), 1);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->phase, SemanticPhase::kInspected);
  h.apply(path(21));  // T_e elapsed, but nothing is pending
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
}

TEST(Semantics, FinishedSemanticReopensWhenItsMeshGrows) {
  Harness h;
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(path(32));
  ASSERT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
  h.apply(sem(33, 1, kS1, 0, 0.7, 120));  // +20 %: below the 25 % threshold
  EXPECT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
  h.apply(sem(34, 1, kS1, 2, 0.6, 125));  // +25 %: reopened, with holes
  const auto s = findSemantic(h.m.status(), 1);
  EXPECT_EQ(s->phase, SemanticPhase::kDetected);
  EXPECT_EQ(s->reopen_count, 1u);
  // Exploration started at 32; after T_e the reopened semantic gets hole coverage again.
  h.apply(plan(35, PlanStatus::kFound, 20));
  h.apply(path(53));
  EXPECT_EQ(h.m.mode(), Mode::kHoleCoverage);
  EXPECT_EQ(h.m.status().active_semantic, 1);
  EXPECT_DOUBLE_EQ(h.m.status().behaviour_time_left_s, 30.0);  // a fresh T_hc
}

TEST(Semantics, ReopenCanBeDisabled) {
  sv::Params p = testParams();
  p.reopen_face_growth = 0.0;
  Harness h(p);
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(path(32));
  h.apply(sem(33, 1, kS1, 2, 0.5, 1000));
  EXPECT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
}

TEST(Inspection, AnotherTourWhileToursGainUpToTheLimit) {
  sv::Params p = testParams();
  p.max_inspection_passes = 3;
  Harness h(p);
  h.applyAll(script(Start::kInspectionFlying));  // share 0.1, tour 1 planned at 22
  h.apply(sem(30, 1, kS1, 0, 0.6));
  auto r = h.apply(path(32));                       // +50 %: a second tour
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(findSemantic(h.m.status(), 1)->inspection_passes, 1u);
  ASSERT_EQ(kinds(r), std::vector<Kind>{Kind::kRequestPlan});
  EXPECT_EQ(r.actions[0].plan.behaviour, Behaviour::kInspection);
  EXPECT_EQ(r.actions[0].plan.semantic, 1);
  h.apply(plan(33, PlanStatus::kFound, 10.0));
  h.apply(sem(40, 1, kS1, 0, 0.9));
  h.apply(path(44));                                // +30 %: a third
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  h.apply(plan(45, PlanStatus::kFound, 10.0));
  h.apply(sem(50, 1, kS1, 0, 0.95));
  h.apply(path(56));                                // the limit: done
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  const auto s = findSemantic(h.m.status(), 1);
  EXPECT_EQ(s->phase, SemanticPhase::kInspected);
  EXPECT_EQ(s->inspection_passes, 3u);
  EXPECT_NE(s->last_reason.find("3 inspection tours"), std::string::npos);
}

TEST(Inspection, ATourThatGainsTooLittleEndsThePasses) {
  Harness h;
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(sem(30, 1, kS1, 0, 0.11));  // +1 %, below min_inspection_pass_gain
  h.apply(path(32));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  EXPECT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
  EXPECT_NE(findSemantic(h.m.status(), 1)->last_reason.find("gained 1 %"), std::string::npos);
}

TEST(Inspection, AnotherTourWaitsWhenTheTimeLeftIsForTheOthersFirstTours) {
  Harness h;
  h.applyAll(script(Start::kInspectionPlanning));  // semantic 1 (100 faces), inspection requested at 21
  h.apply(sem(21.5, 2, {kS1.x + 30, kS1.y, kS1.z}, 0, 0.0, 100000));  // a huge one waits for its first tour
  h.apply(plan(22, PlanStatus::kFound, 10.0));
  h.apply(sem(30, 1, kS1, 0, 0.6));
  h.apply(path(32));  // +50 %: another tour would be due, but 100000 faces at ~0.2 s each do not fit
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 2);
  const auto s1 = findSemantic(h.m.status(), 1);
  EXPECT_EQ(s1->phase, SemanticPhase::kHolesDone);
  EXPECT_NE(s1->last_reason.find("another tour waits for the other semantics' first"), std::string::npos)
      << s1->last_reason;
  // Semantic 2's tour done, semantic 1 gets its further tours.
  h.apply(plan(33, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 1);
}

TEST(Inspection, AnotherTourIsFlownAtOnceWhenTimeAllowsTheOthersToo) {
  Harness h;
  h.applyAll(script(Start::kInspectionPlanning));
  h.apply(sem(21.5, 2, {kS1.x + 30, kS1.y, kS1.z}, 0, 0.0, 100));  // a small one waits
  h.apply(plan(22, PlanStatus::kFound, 10.0));
  h.apply(sem(30, 1, kS1, 0, 0.6));
  h.apply(path(32));
  EXPECT_EQ(h.m.status().active_semantic, 1);
  EXPECT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspection);
  EXPECT_EQ(h.last_plan.semantic, 1);
}

TEST(Inspection, NewHolesComeBeforeAnotherTour) {
  Harness h;
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(sem(30, 1, kS1, 0, 0.6));
  h.apply(sem(31, 2, {5, 0, 0}, 3));  // a new semantic with holes
  h.apply(path(32));
  EXPECT_EQ(h.m.mode(), Mode::kHoleCoverage);
  EXPECT_EQ(h.m.status().active_semantic, 2);
}

TEST(Inspection, AFailedSemanticIsRetriedAfterTheOthers) {
  Harness h;
  h.applyAll(script(Start::kInspectionPlanning));  // semantic 1 at kS1, inspection requested at 21
  h.apply(sem(21.5, 2, {kS1.x + 30, kS1.y, kS1.z}, 0));  // a second one, farther away
  h.applyAll({plan(22, PlanStatus::kNoPath), tick(23), plan(24, PlanStatus::kNoPath), tick(25),
               plan(26, PlanStatus::kNoPath)});
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 2);  // the nearer one waits
  EXPECT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kHolesDone);
  h.apply(plan(27, PlanStatus::kFound, 10.0));
  h.apply(path(40));
  EXPECT_EQ(h.m.status().active_semantic, 1);  // retried last
}

// With time left and nothing else to do, a semantic below target gets residual sweeps (the planner
// asked to search harder), then the mission returns home naming the faces judged unreachable.
TEST(ResidualSweeps, UseTheTimeLeftThenNameTheUnreachableFaces) {
  sv::Params p = testParams();
  p.max_residual_sweeps = 2;
  Harness h(p);
  h.applyAll(script(Start::kInspectionFlying));     // semantic 1 at 10 %, tour 1 flying
  h.apply(sem(30, 1, kS1, 0, 0.74));
  h.apply(path(32));                                 // another tour is requested (+64 %)
  EXPECT_EQ(h.last_plan.effort, 0u);
  h.apply(planResidual(33, PlanStatus::kNoGain, 40));
  ASSERT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  EXPECT_EQ(findSemantic(h.m.status(), 1)->unreachable_faces, 40u);

  // Exploration has nothing left: a sweep, not home.
  h.apply(plan(34, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 1);
  EXPECT_EQ(h.last_plan.behaviour, Behaviour::kInspection);
  EXPECT_EQ(h.last_plan.effort, 1u);
  auto s = findSemantic(h.m.status(), 1);
  EXPECT_EQ(s->sweeps, 1u);
  EXPECT_NE(s->last_reason.find("residual sweep 1 of 2: 74.0 % inspected"), std::string::npos) << s->last_reason;

  // The sweep finds views for some of them; the tour is flown.
  h.apply(planResidual(35, PlanStatus::kFound, 12, 20.0));
  h.apply(sem(50, 1, kS1, 0, 0.9));
  h.apply(path(56));                                 // +16 %: another tour of the same sweep
  EXPECT_EQ(h.last_plan.effort, 1u);
  h.apply(planResidual(57, PlanStatus::kNoGain, 12));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);

  // The second sweep, the final one, then home.
  h.apply(plan(58, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.last_plan.effort, 2u);
  h.apply(planResidual(59, PlanStatus::kNoGain, 12));
  h.apply(plan(60, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.last_plan.effort, 3u);
  EXPECT_NE(findSemantic(h.m.status(), 1)->last_reason.find("final sweep: 90.0 % inspected"), std::string::npos);
  h.apply(planResidual(61, PlanStatus::kNoGain, 12));
  h.apply(plan(62, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kReturnHome);
  const std::string why = h.m.status().end_reason;
  EXPECT_NE(why.find("nothing left to explore or inspect"), std::string::npos) << why;
  EXPECT_NE(why.find("semantic 1 at 90.0 % after 2 residual sweeps and the final sweep, 12 of 100 faces judged "
                     "unreachable (no collision-free viewpoint within l_max and theta_max inspects them)"),
            std::string::npos)
      << why;
}

// One residual sweep and no final one; semantic 1 at 74 % with `residual` faces judged
// unreachable, its sweep just started (exploration had nothing left).
sv::Params oneSweep() {
  sv::Params p = testParams();
  p.max_residual_sweeps = 1;
  p.final_sweep = false;
  return p;
}
void startTheSweep(Harness& h, std::uint32_t residual) {
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(sem(30, 1, kS1, 0, 0.74));
  h.apply(path(32));
  h.apply(planResidual(33, PlanStatus::kNoGain, residual));
  h.apply(plan(34, PlanStatus::kNoGain));
}

// With most of the budget left, a semantic whose sweeps still raise its share is swept again past
// max_residual_sweeps, until a sweep inspects nothing more.
TEST(ResidualSweeps, GoOnWhileTheyGainAndMuchOfTheBudgetIsLeft) {
  Harness h(oneSweep());
  startTheSweep(h, 5);
  ASSERT_EQ(h.m.mode(), Mode::kInspection);
  h.apply(planResidual(35, PlanStatus::kFound, 5, 20.0));
  h.apply(sem(50, 1, kS1, 0, 0.85));
  h.apply(path(56));
  h.apply(planResidual(57, PlanStatus::kNoGain, 5));
  ASSERT_EQ(h.m.mode(), Mode::kExploration);
  h.apply(plan(58, PlanStatus::kNoGain));  // 942 s of 1000 left, the sweep gained: another
  ASSERT_EQ(h.m.mode(), Mode::kInspection) << h.m.status().end_reason;
  EXPECT_EQ(h.last_plan.effort, 2u);
  const auto s = findSemantic(h.m.status(), 1);
  EXPECT_NE(s->last_reason.find("further residual sweep 2: 85.0 % inspected"), std::string::npos) << s->last_reason;
  h.apply(planResidual(59, PlanStatus::kNoGain, 5));
  h.apply(plan(60, PlanStatus::kNoGain));
  ASSERT_EQ(h.m.mode(), Mode::kReturnHome);
  EXPECT_NE(h.m.status().end_reason.find("semantic 1 at 85.0 % after 2 residual sweeps, 5 of 100 faces judged "
                                         "unreachable (no collision-free viewpoint within l_max and theta_max "
                                         "inspects them); its last sweep inspected nothing more"),
            std::string::npos)
      << h.m.status().end_reason;
}

// Found by a default-world mission (seed 1): every sweep failed because the robot could not reach
// the roadmap, and the end reason named only the faces judged unreachable by an earlier plan.
TEST(ResidualSweeps, ASweepGivenUpSaysWhyItsPlansFailed) {
  Harness h(oneSweep());
  startTheSweep(h, 40);
  ASSERT_EQ(h.m.mode(), Mode::kInspection);
  const std::string cut_off = "the robot cannot reach the inspection roadmap";
  h.apply(planFailed(35, PlanStatus::kNoPath, cut_off));
  EXPECT_NE(h.m.status().last_event.find("no_path: " + cut_off), std::string::npos) << h.m.status().last_event;
  h.applyAll({tick(37), planFailed(38, PlanStatus::kNoPath, cut_off), tick(40),
              planFailed(41, PlanStatus::kNoPath, "\xff\n\x01" + std::string(5000, 'x') + cut_off), tick(43)});
  h.apply(plan(44, PlanStatus::kNoGain));
  ASSERT_EQ(h.m.mode(), Mode::kReturnHome);
  const std::string why = h.m.status().end_reason;
  EXPECT_NE(why.find("semantic 1 at 74.0 %"), std::string::npos) << why;
  EXPECT_NE(why.find("residual sweep gave up after 3 consecutive failures (the last: inspection plan no_path: ???xxx"),
            std::string::npos)
      << why;
  EXPECT_LT(why.size(), 1000u) << "a planner's reason is bounded";
  for (char c : why) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "byte " << int(static_cast<unsigned char>(c));
}

// Once no semantic below target has sweeps left, every semantic not fully inspected gets one
// more round aiming at all its faces, closest first; one already at 100 % is not visited.
TEST(ResidualSweeps, AFinalSweepVisitsEverySemanticNotFullyInspected) {
  Harness h;
  h.applyAll(script(Start::kInspectionFlying));  // semantic 1 (at x = 10) on its first tour
  h.apply(sem(25, 2, kS2, 0, 1.0));              // semantic 2 (at x = -20): fully inspected on the way
  h.apply(sem(30, 1, kS1, 0, 0.99));             // above the 0.98 target: done
  h.apply(path(32));
  ASSERT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
  ASSERT_EQ(h.m.mode(), Mode::kExploration);

  h.apply(plan(33, PlanStatus::kNoGain));
  ASSERT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 1);
  EXPECT_EQ(h.last_plan.effort, 1u);
  EXPECT_NE(findSemantic(h.m.status(), 1)->last_reason.find("final sweep: 99.0 % inspected"), std::string::npos);
  // Above target, the round still asks for a tour (it aims at 100 %), and flies it.
  h.apply(plan(34, PlanStatus::kFound, 8.0));
  ASSERT_EQ(h.m.mode(), Mode::kInspection);
  h.apply(sem(40, 1, kS1, 0, 0.995));
  h.apply(path(42));  // +0.5 %: below the pass gain, the round ends
  EXPECT_EQ(h.m.mode(), Mode::kExploration);

  // Exploration has nothing either: every semantic has had its final sweep, so home.
  h.apply(plan(44, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kReturnHome) << h.m.status().end_reason;
  EXPECT_EQ(findSemantic(h.m.status(), 2)->sweeps, 0u);
  EXPECT_EQ(findSemantic(h.m.status(), 1)->sweeps, 1u);
  EXPECT_EQ(h.m.status().end_reason.find("below target"), std::string::npos) << h.m.status().end_reason;
  // A restarted supervisor remembers which semantics have had it.
  sv::MissionStateMachine restored(testParams());
  restored.restore(45, h.m.checkpoint());
  for (const auto& [id, s] : restored.checkpoint().mission.semantics) EXPECT_EQ(s.final_swept, id == 1) << id;
}

TEST(ResidualSweeps, NeedTimeToSpareAndCanBeDisabled) {
  for (const bool disabled : {false, true}) {
    sv::Params p = testParams();
    p.max_residual_sweeps = disabled ? 0 : 2;
    p.min_sweep_time_s = 2000.0;  // more than the mission has: disabled, time is not the reason
    p.final_sweep = !disabled;
    Harness h(p);
    h.applyAll(script(Start::kInspectionFlying));
    h.apply(sem(30, 1, kS1, 0, 0.11));  // +1 %: the passes end
    h.apply(path(32));
    ASSERT_EQ(h.m.mode(), Mode::kExploration);
    h.apply(plan(33, PlanStatus::kNoGain));
    EXPECT_EQ(h.m.mode(), Mode::kReturnHome) << (disabled ? "disabled" : "no time to spare");
    EXPECT_NE(h.m.status().end_reason.find("semantic 1 at 11.0 % after 0 residual sweeps, no face judged unreachable"),
              std::string::npos)
        << h.m.status().end_reason;
    // Only a lack of time is named as one (with sweeps disabled, none would have come anyway).
    const bool names_time = h.m.status().end_reason.find("no time for another sweep") != std::string::npos;
    EXPECT_EQ(names_time, !disabled) << h.m.status().end_reason;
  }
}

// A semantic whose T_hc ran out with holes left may be missing surface its inspected share (of
// the mesh) cannot show: once nothing else is left, it gets another hole coverage round first,
// then the inspection the grown mesh asks for; one round only, and none when disabled.
TEST(ResidualSweeps, HolesLeftWhenTHcRanOutGetAnotherRoundFirst) {
  enum class Then { kDisabled, kMeshCloses, kTimesOutAgain };
  for (const Then then : {Then::kDisabled, Then::kMeshCloses, Then::kTimesOutAgain}) {
    SCOPED_TRACE(static_cast<int>(then));
    sv::Params p = testParams();
    p.max_residual_hole_passes = then == Then::kDisabled ? 0 : 1;
    Harness h(p);
    h.applyAll(script(Start::kHolePlanning));  // semantic 1, 2 holes, hole coverage from 21 s
    h.apply(plan(22, PlanStatus::kFound, 20.0));
    h.apply(tick(51.5));
    h.apply(path(52));  // T_hc (30 s) spent, both holes still there: inspection
    ASSERT_EQ(h.m.mode(), Mode::kInspection);
    h.apply(plan(53, PlanStatus::kFound, 10.0));
    h.apply(sem(60, 1, kS1, 2, 0.99));  // the mesh as it is: above target
    h.apply(path(65));
    ASSERT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
    ASSERT_EQ(h.m.mode(), Mode::kExploration);

    h.apply(plan(66, PlanStatus::kNoGain));  // exploration has nothing left
    if (then == Then::kDisabled) {
      EXPECT_EQ(h.m.mode(), Mode::kInspection);  // straight to the final sweep
      EXPECT_EQ(h.last_plan.behaviour, Behaviour::kInspection);
      continue;
    }
    ASSERT_EQ(h.m.mode(), Mode::kHoleCoverage);
    EXPECT_EQ(h.m.status().active_semantic, 1);
    EXPECT_EQ(h.last_plan.behaviour, Behaviour::kHoleCoverage);
    EXPECT_NEAR(h.m.status().behaviour_time_left_s, 30.0, 1e-9);  // a fresh T_hc
    const auto s = findSemantic(h.m.status(), 1);
    EXPECT_NE(s->last_reason.find("hole coverage again (1 of 1): 2 holes left when T_hc ran out"), std::string::npos)
        << s->last_reason;
    sv::MissionStateMachine restored(p);  // a restarted supervisor knows the round was had
    restored.restore(66, h.m.checkpoint());
    EXPECT_EQ(restored.checkpoint().mission.semantics.begin()->second.residual_hole_passes, 1u);

    if (then == Then::kMeshCloses) {
      // The round's views see into the holes: the mesh closes and grows, its share drops.
      h.apply(plan(67, PlanStatus::kFound, 5.0));
      h.apply(sem(70, 1, kS1, 0, 0.9, 120));
      h.apply(path(73));
      EXPECT_EQ(h.m.mode(), Mode::kInspection);  // the new faces are inspected next
      EXPECT_EQ(h.m.status().active_semantic, 1);
      EXPECT_EQ(h.last_plan.behaviour, Behaviour::kInspection);
      continue;
    }
    // T_hc runs out again with the holes left: no second round, the final sweep comes instead.
    h.apply(plan(67, PlanStatus::kFound, 40.0));
    h.apply(tick(96.5));
    h.apply(path(97));
    ASSERT_EQ(h.m.mode(), Mode::kExploration);
    h.apply(plan(98, PlanStatus::kNoGain));
    EXPECT_EQ(h.m.mode(), Mode::kInspection);
    EXPECT_EQ(h.last_plan.behaviour, Behaviour::kInspection);
    EXPECT_NE(findSemantic(h.m.status(), 1)->last_reason.find("final sweep"), std::string::npos);
  }
}

TEST(ResidualSweeps, ASweepSurvivesASupervisorRestart) {
  sv::Params p = testParams();
  Harness h(p);
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(sem(30, 1, kS1, 0, 0.11));
  h.apply(path(32));
  h.apply(plan(33, PlanStatus::kNoGain));  // sweep 1 requested
  ASSERT_EQ(h.last_plan.effort, 1u);
  sv::MissionStateMachine restored(p);
  restored.restore(40, h.m.checkpoint());
  const auto s = findSemantic(restored.status(), 1);
  EXPECT_EQ(s->sweeps, 1u);
  std::vector<sv::Action> actions;
  for (auto service : {Service::kPlanner, Service::kMapping, Service::kVehicle})
    for (const auto& a : restored.onHeartbeat(41, service, Liveness::kAlive).actions) actions.push_back(a);
  for (const auto& a : restored.tick(42).actions) actions.push_back(a);
  ASSERT_FALSE(actions.empty());
  EXPECT_EQ(actions.back().kind, Kind::kRequestPlan);
  EXPECT_EQ(actions.back().plan.behaviour, Behaviour::kInspection);
  EXPECT_EQ(actions.back().plan.effort, 1u);
}

// Mapping has seen a semantic that meshing (maybe off-board, behind a slow link) has not meshed
// yet when exploration runs out: the robot hovers for its mesh instead of flying home without it.
TEST(MeshWait, ExplorationDoneWaitsForTheMeshOfASemanticMappingHasSeen) {
  Harness h;
  h.applyAll(script(Start::kExplorePlanning));
  h.apply(seen(1, {{3, 60}, {0, 500}}));
  h.apply(seen(1.5, {{3, 90}}));
  const std::uint64_t requests = h.m.status().counters.plan_requests;
  h.apply(plan(2, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  EXPECT_EQ(describe(kinds(h.last)), describe({Kind::kHold}));
  EXPECT_NE(h.m.status().last_event.find("waiting up to 30 s for the meshes of semantics 3 (150 points)"),
            std::string::npos)
      << h.m.status().last_event;
  h.apply(tick(10));
  h.apply(tick(31));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  EXPECT_EQ(h.m.status().counters.plan_requests, requests) << "hovers: no more exploration plans";
  h.apply(sem(31.5, 3, kS1, 0, 0.1));
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 3);
  EXPECT_EQ(h.m.timeline().back().reason, "exploration: no gain left");
}

TEST(MeshWait, EndsAfterMeshWaitNamingTheSemantic) {
  Harness h;
  h.applyAll(script(Start::kExplorePlanning));
  h.apply(seen(1, {{3, 150}, {4, 20}}));
  h.apply(plan(2, PlanStatus::kNoGain));
  h.apply(tick(31.9));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  h.apply(tick(32));
  EXPECT_EQ(h.m.mode(), Mode::kReturnHome);
  const std::string reason = h.m.status().end_reason;
  EXPECT_NE(reason.find("nothing left to explore or inspect (exploration: no gain left)"), std::string::npos) << reason;
  EXPECT_NE(reason.find("no mesh within mesh_wait_s 30 s of semantics 3 (150 points) seen by mapping"),
            std::string::npos)
      << reason;
  EXPECT_EQ(reason.find("4 ("), std::string::npos) << "20 points are below min_sighted_points: " << reason;
}

TEST(MeshWait, NotForFewPointsAMeshedSemanticOrWhenDisabled) {
  enum class Case { kFewPoints, kMeshed, kDisabled };
  for (const Case c : {Case::kFewPoints, Case::kMeshed, Case::kDisabled}) {
    sv::Params p = testParams();
    if (c == Case::kDisabled) p.mesh_wait_s = 0;
    Harness h(p);
    h.applyAll(script(Start::kExplorePlanning));
    // A mesh too small for the semantic behaviours: meshed, so not waited for.
    if (c == Case::kMeshed) h.apply(sem(0.5, 3, kS1, 0, 0.1, 5));
    h.apply(seen(1, {{3, c == Case::kFewPoints ? 99u : 5000u}}));
    h.apply(plan(2, PlanStatus::kNoGain));
    EXPECT_EQ(h.m.mode(), Mode::kReturnHome) << static_cast<int>(c);
  }
}

}  // namespace
