// Which semantic next, and why: the scheduler's queries and round bookkeeping on hand-made states.
#include "supervisor/semantic_scheduler.hpp"

#include <gtest/gtest.h>

namespace swap::supervisor {
namespace {

SemanticRecord semantic(SemanticId id, Vec3 centroid, SemanticPhase phase, std::uint32_t holes, double share) {
  SemanticRecord r;
  r.status.id = id;
  r.status.centroid = centroid;
  r.status.phase = phase;
  r.status.holes = holes;
  r.status.faces = 100;
  r.status.inspected_share = share;
  return r;
}

TEST(SemanticScheduler, HolesFirstClosestFirstDeferredLastTiesToTheLowerId) {
  const SemanticScheduler s{Params{}};
  MissionState m;
  m.semantics[1] = semantic(1, {10, 0, 0}, SemanticPhase::kDetected, 0, 0.1);  // no holes: inspection only
  m.semantics[2] = semantic(2, {20, 0, 0}, SemanticPhase::kDetected, 3, 0.1);
  m.semantics[3] = semantic(3, {5, 0, 0}, SemanticPhase::kDetected, 3, 0.1);
  EXPECT_EQ(s.closest(m, {0, 0, 0}, true), 3);
  EXPECT_EQ(s.closest(m, {0, 0, 0}, false), 3);
  m.semantics[3].deferred = true;
  EXPECT_EQ(s.closest(m, {0, 0, 0}, false), 1) << "deferred: after every other";
  EXPECT_EQ(s.closest(m, {0, 0, 0}, true), 2);
  m.semantics[4] = semantic(4, {-10, 0, 0}, SemanticPhase::kDetected, 0, 0.1);  // as far as 1
  EXPECT_EQ(s.closest(m, {0, 0, 0}, false), 1);
  m.semantics[1].status.faces = 5;  // below min_semantic_faces: not worth a behaviour
  EXPECT_EQ(s.closest(m, {0, 0, 0}, false), 4);
}

TEST(SemanticScheduler, SweepsComeHolesFirstThenResidualByFewestSweepsThenFinal) {
  Params p;
  p.max_residual_sweeps = 2;
  const SemanticScheduler s{p};
  MissionState m;
  m.semantics[1] = semantic(1, {1, 0, 0}, SemanticPhase::kInspected, 0, 0.90);  // below target
  m.semantics[2] = semantic(2, {9, 0, 0}, SemanticPhase::kInspected, 0, 0.99);  // above target, below 100 %
  EXPECT_FALSE(s.sweepCandidate(m, {0, 0, 0}, {p.min_sweep_time_s - 1, 0})) << "no time to spare";
  auto next = s.sweepCandidate(m, {0, 0, 0}, {1000, 0});
  ASSERT_TRUE(next);
  EXPECT_EQ(next->id, 1);
  EXPECT_EQ(next->kind, Sweep::Kind::kResidual);
  m.semantics[1].status.sweeps = 2;  // its sweeps used up: the final sweep of the closest below 100 %
  next = s.sweepCandidate(m, {0, 0, 0}, {1000, 0});
  ASSERT_TRUE(next);
  EXPECT_EQ(next->kind, Sweep::Kind::kFinal);
  EXPECT_EQ(next->id, 1);
  m.semantics[3] = semantic(3, {50, 0, 0}, SemanticPhase::kHolesDone, 2, 0.5);
  m.semantics[3].holes_timed_out = true;  // T_hc ran out with holes left: another round first
  next = s.sweepCandidate(m, {0, 0, 0}, {1000, 0});
  ASSERT_TRUE(next);
  EXPECT_EQ(next->id, 3);
  EXPECT_EQ(next->kind, Sweep::Kind::kHoles);
  const auto what = s.beginSweep(m.semantics[3], next->kind);
  EXPECT_EQ(what, "hole coverage again (1 of 1): 2 holes left when T_hc ran out");
  EXPECT_EQ(m.semantics[3].status.phase, SemanticPhase::kHoleCoverage);
}

// Past its residual sweeps and the final one, a semantic below target is swept on while more than
// a third of the budget is left, its last sweep raised its share and its planner does not judge
// every open face unreachable: a mission does not go home early with work left it can do.
TEST(SemanticScheduler, SweepsGoOnWhileABudgetThirdIsLeftAndTheyGain) {
  Params p;
  p.max_residual_sweeps = 2;
  p.mission_time_budget_s = 1800;
  const SemanticScheduler s{p};
  MissionState m;
  m.semantics[1] = semantic(1, {1, 0, 0}, SemanticPhase::kInspected, 0, 0.80);
  SemanticRecord& r = m.semantics[1];
  r.status.sweeps = 3;  // two residual sweeps and the final one
  r.final_swept = true;
  r.share_at_sweep_start = 0.70;   // the final sweep raised it by 10 points
  r.status.unreachable_faces = 5;  // of 20 open
  const SemanticScheduler::SweepTime much_left{1000, 700}, third_left{1000, 600};
  auto next = s.sweepCandidate(m, {0, 0, 0}, much_left);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->kind, Sweep::Kind::kResidual);
  EXPECT_FALSE(s.sweepCandidate(m, {0, 0, 0}, third_left)) << "a third of the budget left: home";
  EXPECT_EQ(s.beginSweep(r, next->kind),
            "further residual sweep 3: 80.0 % inspected, below the target 98.0 %, its last sweep gained and more "
            "than 33.3 % of the budget is left");
  EXPECT_DOUBLE_EQ(r.share_at_sweep_start, 0.80);
  r.status.phase = SemanticPhase::kInspected;
  EXPECT_FALSE(s.sweepCandidate(m, {0, 0, 0}, much_left)) << "the sweep raised nothing";
  EXPECT_NE(s.belowTargetSummary(m).find("its last sweep inspected nothing more"), std::string::npos)
      << s.belowTargetSummary(m);
  r.status.inspected_share = 0.85;  // it did raise it, but every open face is judged unreachable
  r.status.unreachable_faces = 15;
  EXPECT_FALSE(s.sweepCandidate(m, {0, 0, 0}, much_left));
  r.status.unreachable_faces = 10;
  EXPECT_TRUE(s.sweepCandidate(m, {0, 0, 0}, much_left));
  Params never = p;
  never.sweep_on_while_budget_left = 1.0;
  EXPECT_FALSE(SemanticScheduler{never}.sweepCandidate(m, {0, 0, 0}, {1000, 1800})) << "disabled";
}

TEST(SemanticScheduler, ToursAreCountedAndThoseThatEndedLower) {
  const SemanticScheduler s{Params{}};
  MissionState m;
  m.semantics[1] = semantic(1, {1, 0, 0}, SemanticPhase::kInspection, 0, 0.40);
  m.semantics[1].share_before_tour = 0.10;
  s.afterTour(m, 1, false, 1000);                // +30 points
  m.semantics[1].status.inspected_share = 0.30;  // marks lost on the way
  s.afterTour(m, 1, false, 1000);
  EXPECT_EQ(m.semantics[1].status.tours, 2u);
  EXPECT_EQ(m.semantics[1].status.negative_gain_tours, 1u);
}

TEST(SemanticScheduler, AfterATourAnotherFollowsWhileItGainsElseTheRoundEnds) {
  Params p;
  p.min_inspection_pass_gain = 0.05;
  const SemanticScheduler s{p};
  MissionState m;
  m.semantics[1] = semantic(1, {1, 0, 0}, SemanticPhase::kInspection, 0, 0.40);
  m.semantics[1].share_before_tour = 0.10;
  EXPECT_FALSE(s.afterTour(m, 1, false, 1000)) << "gained 30 points: another tour";
  EXPECT_EQ(m.semantics[1].status.last_reason, "inspection tour 1 flown, another for the faces left");
  m.semantics[1].status.inspected_share = 0.42;  // the next tour gains 2 points
  const auto end = s.afterTour(m, 1, false, 1000);
  ASSERT_TRUE(end);
  EXPECT_EQ(end->phase, SemanticPhase::kInspected);
  EXPECT_EQ(end->reason, "2 inspection tours flown (the last gained 2 %)");
  m.semantics[1].share_before_tour = 0.0;
  m.semantics[1].status.inspection_passes = 0;
  EXPECT_TRUE(s.afterTour(m, 1, /*holes_waiting=*/true, 1000)) << "new holes come before another tour";
}

TEST(SemanticScheduler, AGrownMeshReopensAFinishedSemantic) {
  const SemanticScheduler s{Params{}};
  auto r = semantic(1, {0, 0, 0}, SemanticPhase::kInspected, 0, 0.99);
  r.faces_when_finished = 100;
  r.status.faces = 120;
  EXPECT_FALSE(s.reopenIfGrown(r));
  r.status.faces = 125;  // + 25 %
  EXPECT_EQ(s.reopenIfGrown(r), "reopened: mesh grew from 100 to 125 faces");
  EXPECT_EQ(r.status.phase, SemanticPhase::kDetected);
  EXPECT_EQ(r.status.reopen_count, 1u);
}

TEST(SemanticScheduler, AwaitedMeshesAreSightingsWithEnoughPointsNotGivenUp) {
  const SemanticScheduler s{Params{}};  // min_sighted_points 100
  MissionState m;
  m.sightings[4] = {150, false};
  m.sightings[5] = {50, false};
  m.sightings[6] = {500, true};
  EXPECT_EQ(s.awaitedMeshes(m), std::vector<SemanticId>{4});
  EXPECT_EQ(SemanticScheduler::describeSightings(m, {4, 6}), "4 (150 points), 6 (500 points)");
}

}  // namespace
}  // namespace swap::supervisor
