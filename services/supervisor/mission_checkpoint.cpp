#include "supervisor/mission_checkpoint.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/file.hpp"
#include "core/json_state.hpp"

namespace swap::supervisor {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "swap-supervisor-checkpoint";
constexpr std::size_t kMaxFileBytes = std::size_t(256) << 20;

using Field = core::JsonField;

json vec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }
Vec3 vec(const Field& f) {
  f.size(3);
  return {f.at(0).number(), f.at(1).number(), f.at(2).number()};
}

json poses(const std::vector<SupervisorCheckpoint::Pose>& ps) {
  json a = json::array();
  for (const auto& p : ps) a.push_back({p.x, p.y, p.z, p.yaw});
  return a;
}
std::vector<SupervisorCheckpoint::Pose> poses(const Field& f) {
  std::vector<SupervisorCheckpoint::Pose> out(f.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Field p = f.at(i);
    p.size(4);
    out[i] = {p.at(0).number(), p.at(1).number(), p.at(2).number(), p.at(3).number()};
  }
  return out;
}

json counters(const Counters& c) {
  return {{"plan_requests", c.plan_requests},
          {"plans_found", c.plans_found},
          {"plan_failures", c.plan_failures},
          {"planner_timeouts", c.planner_timeouts},
          {"paths_sent", c.paths_sent},
          {"paths_arrived", c.paths_arrived},
          {"paths_rejected", c.paths_rejected},
          {"path_timeouts", c.path_timeouts},
          {"stale_results", c.stale_results},
          {"discarded_results", c.discarded_results},
          {"rejected_inputs", c.rejected_inputs},
          {"dropped_timeline_entries", c.dropped_timeline_entries},
          {"planner_compute_time_s", c.planner_compute_time_s},
          {"planned_path_cost_s", c.planned_path_cost_s}};
}
Counters counters(const Field& f) {
  Counters c;
  c.plan_requests = f["plan_requests"].count();
  c.plans_found = f["plans_found"].count();
  c.plan_failures = f["plan_failures"].count();
  c.planner_timeouts = f["planner_timeouts"].count();
  c.paths_sent = f["paths_sent"].count();
  c.paths_arrived = f["paths_arrived"].count();
  c.paths_rejected = f["paths_rejected"].count();
  c.path_timeouts = f["path_timeouts"].count();
  c.stale_results = f["stale_results"].count();
  c.discarded_results = f["discarded_results"].count();
  c.rejected_inputs = f["rejected_inputs"].count();
  c.dropped_timeline_entries = f["dropped_timeline_entries"].count();
  c.planner_compute_time_s = f["planner_compute_time_s"].number();
  c.planned_path_cost_s = f["planned_path_cost_s"].number();
  return c;
}

constexpr int kModes = static_cast<int>(Mode::kAborted) + 1;
constexpr int kPhases = static_cast<int>(SemanticPhase::kInspected) + 1;
template <class E>
std::string_view nameOf(E e) {
  return toString(e);
}

}  // namespace

std::string encodeCheckpoint(const SupervisorCheckpoint& cp) {
  const MissionState& m = cp.mission.mission;
  json semantics = json::array();
  for (const auto& [id, s] : m.semantics) {
    const SemanticStatus& st = s.status;
    semantics.push_back({{"id", st.id},
                         {"phase", std::string(toString(st.phase))},
                         {"centroid", vec(st.centroid)},
                         {"holes", st.holes},
                         {"faces", st.faces},
                         {"inspected_share", st.inspected_share},
                         {"hole_coverage_time_s", st.hole_coverage_time_s},
                         {"inspection_time_s", st.inspection_time_s},
                         {"inspection_passes", st.inspection_passes},
                         {"reopen_count", st.reopen_count},
                         {"sweeps", st.sweeps},
                         {"tours", st.tours},
                         {"negative_gain_tours", st.negative_gain_tours},
                         {"unreachable_faces", st.unreachable_faces},
                         {"last_reason", st.last_reason},
                         {"hole_time_this_round_s", s.hole_time_this_round_s},
                         {"faces_when_finished", s.faces_when_finished},
                         {"share_before_tour", s.share_before_tour},
                         {"deferred", s.deferred},
                         {"sweeping", s.sweeping},
                         {"tours_later", s.tours_later},
                         {"final_swept", s.final_swept},
                         {"holes_timed_out", s.holes_timed_out},
                         {"residual_hole_passes", s.residual_hole_passes},
                         {"share_at_sweep_start", s.share_at_sweep_start}});
  }
  json sightings = json::array();
  for (const auto& [id, s] : m.sightings) sightings.push_back({id, s.points, s.given_up});
  json timeline = json::array();
  for (const auto& t : m.timeline.entries())
    timeline.push_back({{"time_s", t.time_s},
                        {"mode", std::string(toString(t.mode))},
                        {"semantic", t.semantic},
                        {"reason", t.reason}});
  json history = json::array();
  for (const auto& h : cp.history) history.push_back({h.mission_time_s, h.semantic_coverage, h.explored_volume_m3});
  json area = json::array();
  for (const auto& [id, a] : cp.semantic_area) area.push_back({id, a.first, a.second});
  const json doc = {{"format", kFormat},
                    {"version", kCheckpointVersion},
                    {"mission",
                     {{"taken_at_s", cp.mission.taken_at_s},
                      {"start_time_s", m.start_time_s},
                      {"home", vec(m.home)},
                      {"behaviour", std::string(toString(m.behaviour))},
                      {"paused", m.paused},
                      {"active_semantic", m.active_semantic},
                      {"exploration_elapsed_s", m.exploration_elapsed_s},
                      {"next_id", m.next_id},
                      {"use_retrace", m.use_retrace},
                      {"semantics", semantics},
                      {"sightings", sightings},
                      {"timeline", timeline},
                      {"counters", counters(m.counters)},
                      {"end_reason", m.end_reason}}},
                    {"flown", poses(cp.flown)},
                    {"retrace", poses(cp.retrace)},
                    {"history", history},
                    {"compute_total_s", cp.compute_total_s},
                    {"compute_by_behaviour_s", cp.compute_by_behaviour_s},
                    {"semantic_area", area}};
  // Reasons may quote other processes' text: invalid UTF-8 is replaced rather than thrown on.
  return doc.dump(1, ' ', false, json::error_handler_t::replace) + "\n";
}

SupervisorCheckpoint decodeCheckpoint(const std::string& text) {
  const json doc = core::parseJson(text);
  const Field root(doc, "checkpoint");
  core::checkFormat(root, kFormat, kCheckpointVersion);
  SupervisorCheckpoint cp;
  MissionState& m = cp.mission.mission;
  const Field mf = root["mission"];
  cp.mission.taken_at_s = mf["taken_at_s"].number();
  m.start_time_s = mf["start_time_s"].number();
  m.home = vec(mf["home"]);
  m.behaviour = mf["behaviour"].choice<Mode>(kModes, nameOf<Mode>);
  m.paused = mf["paused"].boolean();
  m.active_semantic = static_cast<SemanticId>(mf["active_semantic"].count(65535));
  m.exploration_elapsed_s = mf["exploration_elapsed_s"].number();
  m.next_id = mf["next_id"].count();
  m.use_retrace = mf["use_retrace"].boolean();
  const Field sems = mf["semantics"];
  for (std::size_t i = 0, n = sems.size(); i < n; ++i) {
    const Field s = sems.at(i);
    SemanticRecord out;
    SemanticStatus& st = out.status;
    st.id = static_cast<SemanticId>(s["id"].count(65535));
    st.phase = s["phase"].choice<SemanticPhase>(kPhases, nameOf<SemanticPhase>);
    st.centroid = vec(s["centroid"]);
    st.holes = static_cast<uint32_t>(s["holes"].count(UINT32_MAX));
    st.faces = static_cast<uint32_t>(s["faces"].count(UINT32_MAX));
    st.inspected_share = s["inspected_share"].number();
    st.hole_coverage_time_s = s["hole_coverage_time_s"].number();
    st.inspection_time_s = s["inspection_time_s"].number();
    st.inspection_passes = static_cast<uint32_t>(s["inspection_passes"].count(UINT32_MAX));
    st.reopen_count = static_cast<uint32_t>(s["reopen_count"].count(UINT32_MAX));
    st.sweeps = static_cast<uint32_t>(s["sweeps"].count(UINT32_MAX));
    st.tours = static_cast<uint32_t>(s["tours"].count(UINT32_MAX));
    st.negative_gain_tours = static_cast<uint32_t>(s["negative_gain_tours"].count(UINT32_MAX));
    st.unreachable_faces = static_cast<uint32_t>(s["unreachable_faces"].count(UINT32_MAX));
    st.last_reason = s["last_reason"].text();
    out.hole_time_this_round_s = s["hole_time_this_round_s"].number();
    out.faces_when_finished = static_cast<uint32_t>(s["faces_when_finished"].count(UINT32_MAX));
    out.share_before_tour = s["share_before_tour"].number();
    out.deferred = s["deferred"].boolean();
    out.sweeping = s["sweeping"].boolean();
    out.tours_later = s["tours_later"].boolean();
    out.final_swept = s["final_swept"].boolean();
    out.holes_timed_out = s["holes_timed_out"].boolean();
    out.residual_hole_passes = static_cast<uint32_t>(s["residual_hole_passes"].count(UINT32_MAX));
    out.share_at_sweep_start = s["share_at_sweep_start"].number();
    if (!m.semantics.emplace(st.id, std::move(out)).second)
      s["id"].fail("semantic " + std::to_string(st.id) + " twice");
  }
  const Field sightings = mf["sightings"];
  for (std::size_t i = 0, n = sightings.size(); i < n; ++i) {
    const Field s = sightings.at(i);
    s.size(3);
    const auto id = static_cast<SemanticId>(s.at(0).count(65535));
    if (!m.sightings.emplace(id, Sighting{s.at(1).count(), s.at(2).boolean()}).second)
      s.at(0).fail("sighting " + std::to_string(id) + " twice");
  }
  const Field tl = mf["timeline"];
  std::vector<ModeChange> timeline;
  for (std::size_t i = 0, n = tl.size(); i < n; ++i) {
    const Field t = tl.at(i);
    timeline.push_back({t["time_s"].number(), t["mode"].choice<Mode>(kModes, nameOf<Mode>),
                        static_cast<SemanticId>(t["semantic"].count(65535)), t["reason"].text()});
  }
  m.timeline.assign(std::move(timeline));
  m.counters = counters(mf["counters"]);
  m.end_reason = mf["end_reason"].text();
  cp.flown = poses(root["flown"]);
  cp.retrace = poses(root["retrace"]);
  const Field hist = root["history"];
  for (std::size_t i = 0, n = hist.size(); i < n; ++i) {
    const Field h = hist.at(i);
    h.size(3);
    cp.history.push_back({h.at(0).number(), h.at(1).number(), h.at(2).number()});
  }
  cp.compute_total_s = root["compute_total_s"].number();
  const Field by = root["compute_by_behaviour_s"];
  by.size(cp.compute_by_behaviour_s.size());
  for (std::size_t i = 0; i < cp.compute_by_behaviour_s.size(); ++i) cp.compute_by_behaviour_s[i] = by.at(i).number();
  const Field area = root["semantic_area"];
  for (std::size_t i = 0, n = area.size(); i < n; ++i) {
    const Field a = area.at(i);
    a.size(3);
    cp.semantic_area[static_cast<SemanticId>(a.at(0).count(65535))] = {a.at(1).number(), a.at(2).number()};
  }
  return cp;
}

void saveCheckpoint(const std::string& path, const SupervisorCheckpoint& checkpoint) {
  core::writeFileAtomically(path, encodeCheckpoint(checkpoint));
}

std::optional<SupervisorCheckpoint> loadCheckpoint(const std::string& path) {
  return core::loadStateFile(path, kMaxFileBytes, decodeCheckpoint);
}

}  // namespace swap::supervisor
