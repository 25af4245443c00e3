// The supervisor's state file: a mission saved, encoded, decoded and restored goes on where it
// was; bad files are refused with the field they got wrong.
#include "supervisor/mission_checkpoint.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/file.hpp"
#include "core/temp_dir.hpp"
#include "supervisor/mission_state_machine.hpp"

namespace sv = swap::supervisor;
using sv::Mode;
using testing::HasSubstr;

namespace {

constexpr sv::Service kAll[] = {sv::Service::kPlanner, sv::Service::kMapping, sv::Service::kVehicle};

std::optional<std::uint64_t> requestIn(const sv::StepResult& r) {
  for (const auto& a : r.actions)
    if (a.kind == sv::Action::Kind::kRequestPlan) return a.plan.request_id;
  return std::nullopt;
}

// A mission 40 s in: started at t = 10 from (1, 2, 3), one semantic seen, one exploration path flown.
sv::MissionStateMachine missionUnderWay() {
  sv::MissionStateMachine m;
  for (auto s : kAll) m.onHeartbeat(10, s, sv::Liveness::kAlive);
  m.onRobotPosition(10, {1, 2, 3});
  const auto id = requestIn(m.onCommand(10, sv::Command::kStart));
  EXPECT_TRUE(id);
  m.onPlanResult(11, {*id, sv::PlanStatus::kFound, 5.0, 0.2});
  m.onPathProgress(16, *id, sv::PathProgress::kArrived);
  m.onSemanticUpdate(20, {7, {4, 0, 2}, 2, 0.25, 120});
  m.tick(50);
  return m;
}

sv::SupervisorCheckpoint withNodeState(const sv::MissionStateMachine& m) {
  sv::SupervisorCheckpoint cp;
  cp.mission = m.checkpoint();
  cp.flown = {{1, 2, 3, 0}, {2, 2, 3, 0.5}};
  cp.retrace = cp.flown;
  cp.history = {{0, 0, 0}, {5, 0.1, 40}};
  cp.compute_total_s = 0.2;
  cp.compute_by_behaviour_s = {0.2, 0, 0, 0};
  cp.semantic_area[7] = {1.5, 6.0};
  return cp;
}

using swap::core::TempDir;

}  // namespace

TEST(MissionCheckpoint, RestoredMissionHoldsThenGoesOnWhereItWas) {
  const auto before = missionUnderWay();
  const auto decoded = sv::decodeCheckpoint(sv::encodeCheckpoint(withNodeState(before)));

  sv::MissionStateMachine after;
  after.restore(60, decoded.mission);
  EXPECT_EQ(after.mode(), Mode::kHold);  // until the services are seen again
  const auto st = after.status();
  EXPECT_DOUBLE_EQ(st.mission_time_s, 50.0);  // mission time runs on from the old start
  EXPECT_EQ(st.resume_mode, before.status().resume_mode);
  ASSERT_EQ(st.semantics.size(), 1u);
  EXPECT_EQ(st.semantics[0].id, 7);
  EXPECT_EQ(st.semantics[0].faces, 120u);
  EXPECT_EQ(st.counters.plan_requests, before.status().counters.plan_requests);
  EXPECT_EQ(after.timeline().size(), before.timeline().size() + 1);  // + the hold of the restart
  EXPECT_THAT(after.timeline().back().reason, HasSubstr("supervisor restarted"));

  std::optional<std::uint64_t> request;
  for (auto s : kAll) {
    const auto r = after.onHeartbeat(61, s, sv::Liveness::kAlive);
    if (!request) request = requestIn(r);
  }
  EXPECT_EQ(after.mode(), before.mode());
  ASSERT_TRUE(request) << "the resumed behaviour asks the planner again";
  EXPECT_GE(*request, before.checkpoint().mission.next_id);  // no id of the old instance is reused
}

TEST(MissionCheckpoint, SemanticsSeenWithoutAMeshSurviveTheRestart) {
  // Semantic 9 was seen by mapping (150 points) but has no mesh: a restarted supervisor whose
  // exploration then ends still waits for its mesh, unless the old one had waited in vain.
  for (const bool given_up : {false, true}) {
    sv::MissionStateMachine before;  // exploring, no mesh yet
    for (auto s : kAll) before.onHeartbeat(10, s, sv::Liveness::kAlive);
    before.onRobotPosition(10, {1, 2, 3});
    const auto id = requestIn(before.onCommand(10, sv::Command::kStart));
    ASSERT_TRUE(id);
    before.onPlanResult(11, {*id, sv::PlanStatus::kFound, 5.0, 0.2});
    before.onSemanticSighting(12, {{9, 100}});
    before.onSemanticSighting(13, {{9, 50}});
    before.tick(14);
    auto cp = sv::decodeCheckpoint(sv::encodeCheckpoint(withNodeState(before))).mission;
    auto& sightings = cp.mission.sightings;
    ASSERT_EQ(sightings.size(), 1u);
    EXPECT_EQ(sightings.begin()->first, 9);
    EXPECT_EQ(sightings.at(9).points, 150u);
    EXPECT_FALSE(sightings.at(9).given_up);
    sightings.at(9).given_up = given_up;
    sv::MissionStateMachine after;
    after.restore(60, cp);
    std::optional<std::uint64_t> request;
    for (auto s : kAll) {
      const auto r = after.onHeartbeat(61, s, sv::Liveness::kAlive);
      if (!request) request = requestIn(r);
    }
    ASSERT_TRUE(request);
    ASSERT_EQ(after.mode(), Mode::kExploration);
    after.onPlanResult(62, {*request, sv::PlanStatus::kNoGain, 0.0, 0.1});
    const std::string event = after.status().last_event;
    if (given_up) {
      EXPECT_THAT(event, testing::Not(HasSubstr("waiting up to"))) << event;
    } else {
      EXPECT_THAT(event, HasSubstr("meshes of semantics 9 (150 points)")) << event;
    }
  }
  auto meshed = missionUnderWay();
  meshed.onSemanticSighting(51, {{7, 400}});
  auto cp = meshed.checkpoint();
  EXPECT_TRUE(cp.mission.sightings.empty()) << "7 has a mesh: not a sighting";
  cp.mission.sightings[7] = {10, false};
  sv::MissionStateMachine m;
  try {
    m.restore(60, cp);
    FAIL() << "restored a sighting of a meshed semantic";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("sighting 7"));
  }
}

TEST(MissionCheckpoint, NodeStateSurvivesTheRoundTrip) {
  const auto cp = withNodeState(missionUnderWay());
  const auto back = sv::decodeCheckpoint(sv::encodeCheckpoint(cp));
  ASSERT_EQ(back.flown.size(), 2u);
  EXPECT_DOUBLE_EQ(back.flown[1].yaw, 0.5);
  EXPECT_EQ(back.history.size(), 2u);
  EXPECT_DOUBLE_EQ(back.semantic_area.at(7).second, 6.0);
  EXPECT_DOUBLE_EQ(back.mission.mission.home.z, 3.0);
  EXPECT_EQ(back.mission.mission.behaviour, cp.mission.mission.behaviour);
}

TEST(MissionCheckpoint, TextThatIsNotUtf8IsSavedNotThrownOn) {
  auto cp = withNodeState(missionUnderWay());
  cp.mission.mission.end_reason = "cut short \xe2\x82";
  const auto back = sv::decodeCheckpoint(sv::encodeCheckpoint(cp));
  EXPECT_EQ(back.mission.mission.end_reason.rfind("cut short ", 0), 0u) << back.mission.mission.end_reason;
}

TEST(MissionCheckpoint, ACheckpointFromAnotherRunIsRefused) {
  const auto cp = missionUnderWay().checkpoint();
  sv::MissionStateMachine fresh;
  try {
    fresh.restore(5, cp);  // taken at 50 s: a clock that restarted
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("another clock or run"));
  }
  EXPECT_EQ(fresh.mode(), Mode::kIdle);  // unchanged
  auto started = missionUnderWay();
  EXPECT_THROW(started.restore(60, cp), std::invalid_argument);
}

TEST(MissionCheckpoint, BadFilesNameTheField) {
  const std::string good = sv::encodeCheckpoint(withNodeState(missionUnderWay()));
  const auto refused = [](const std::string& text, const std::string& what) {
    try {
      sv::decodeCheckpoint(text);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const sv::CheckpointError& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  refused("{\"format\": ", "not JSON");
  refused("[-0.79280877270E2282]", "not JSON");  // found by tests/fuzz: a number beyond a double
  refused("[]", "must be an object");
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  refused(edit("\"version\": " + std::to_string(sv::kCheckpointVersion), "\"version\": 9"), "checkpoint.version");
  refused(edit("\"final_swept\"", "\"final_swept_\""), "checkpoint.mission.semantics[0].final_swept: missing");
  refused(edit("\"behaviour\": \"", "\"behaviour\": \"flying_"), "checkpoint.mission.behaviour: unknown value");
  refused(edit("\"next_id\": ", "\"next_id\": -"), "checkpoint.mission.next_id");
  refused(edit("\"faces\": 120", "\"faces\": \"many\""), "checkpoint.mission.semantics[0].faces");
  refused(edit("\"home\": [", "\"home\": [0, "), "checkpoint.mission.home: must have 3 entries");
  refused(edit("\"end_reason\"", "\"end_reason_\""), "checkpoint.mission.end_reason: missing");
}

TEST(MissionCheckpoint, SavedAtomicallyAndLoadedBack) {
  TempDir dir;
  const auto path = dir.file("mission.json");
  EXPECT_FALSE(sv::loadCheckpoint(path));  // none yet
  const auto cp = withNodeState(missionUnderWay());
  sv::saveCheckpoint(path, cp);
  const auto back = sv::loadCheckpoint(path);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->mission.mission.semantics.size(), 1u);
  // A failed save (here: no such directory) says why and leaves nothing behind.
  EXPECT_THROW(sv::saveCheckpoint(dir.file("absent/mission.json"), cp), swap::core::FileError);
  std::ofstream(path, std::ios::trunc) << "{ torn";
  try {
    sv::loadCheckpoint(path);
    FAIL() << "expected an error";
  } catch (const sv::CheckpointError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
}
