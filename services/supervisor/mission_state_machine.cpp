#include "supervisor/mission_state_machine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace swap::supervisor {
namespace {

constexpr double kNever = std::numeric_limits<double>::lowest();
constexpr std::size_t kMaxPlanReason = 240;  // characters of a planner's reason kept in events and reasons

// Text from another process, for events and reasons: printable ASCII and bounded (a control
// character or a UTF-8 sequence cut short would make the checkpoint's JSON invalid); each byte
// of a multi-byte character becomes a '?'.
std::string boundedText(const std::string& text, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && out.size() < max; ++i)
    out += text[i] >= 0x20 && text[i] < 0x7f ? text[i] : '?';
  return out;
}

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

std::string seconds(double s) {
  std::ostringstream out;
  out.precision(3);
  out << s << " s";
  return out.str();
}

std::string percent(double share) {
  std::ostringstream out;
  out << std::fixed;
  out.precision(1);
  out << std::floor(1000.0 * share + 1e-9) / 10.0 << " %";  // floored: 97.99 % is not "98.0 %"
  return out.str();
}

// The planner behaviour that serves a working mode.
std::optional<Behaviour> behaviourOf(Mode mode) {
  switch (mode) {
    case Mode::kExploration: return Behaviour::kExploration;
    case Mode::kHoleCoverage: return Behaviour::kHoleCoverage;
    case Mode::kInspection: return Behaviour::kInspection;
    case Mode::kReturnHome: return Behaviour::kReturnHome;
    default: return std::nullopt;
  }
}

bool isSemanticBehaviour(Mode mode) { return mode == Mode::kHoleCoverage || mode == Mode::kInspection; }

// Exploration, hole coverage or inspection: the behaviours the failsafes interrupt.
bool isWorking(Mode mode) { return mode == Mode::kExploration || isSemanticBehaviour(mode); }

bool isTerminal(Mode mode) { return mode == Mode::kDone || mode == Mode::kAborted; }

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("supervisor params: ") + field + " " + what);
}

}  // namespace

std::string_view toString(Mode mode) {
  switch (mode) {
    case Mode::kIdle: return "idle";
    case Mode::kExploration: return "exploration";
    case Mode::kHoleCoverage: return "hole_coverage";
    case Mode::kInspection: return "inspection";
    case Mode::kPaused: return "paused";
    case Mode::kHold: return "hold";
    case Mode::kReturnHome: return "return_home";
    case Mode::kDone: return "done";
    case Mode::kAborted: return "aborted";
  }
  return "unknown";
}

std::string_view toString(Behaviour behaviour) {
  switch (behaviour) {
    case Behaviour::kExploration: return "exploration";
    case Behaviour::kHoleCoverage: return "hole_coverage";
    case Behaviour::kInspection: return "inspection";
    case Behaviour::kReturnHome: return "return_home";
  }
  return "unknown";
}

std::string_view toString(SemanticPhase phase) {
  switch (phase) {
    case SemanticPhase::kDetected: return "detected";
    case SemanticPhase::kHoleCoverage: return "hole_coverage";
    case SemanticPhase::kHolesDone: return "holes_done";
    case SemanticPhase::kInspection: return "inspection";
    case SemanticPhase::kInspected: return "inspected";
  }
  return "unknown";
}

std::string_view toString(Command command) {
  switch (command) {
    case Command::kStart: return "start";
    case Command::kPause: return "pause";
    case Command::kResume: return "resume";
    case Command::kAbort: return "abort";
    case Command::kReturnHome: return "return_home";
  }
  return "unknown";
}

std::string_view toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kFound: return "found";
    case PlanStatus::kNoGain: return "no_gain";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kTimedOut: return "timed_out";
    case PlanStatus::kMapNotReady: return "map_not_ready";
    case PlanStatus::kInvalid: return "invalid";
  }
  return "unknown";
}

std::string_view toString(Service service) {
  switch (service) {
    case Service::kPlanner: return "planner";
    case Service::kMapping: return "mapping";
    case Service::kVehicle: return "vehicle";
  }
  return "unknown";
}

std::string_view toString(Action::Kind kind) {
  switch (kind) {
    case Action::Kind::kRequestPlan: return "request_plan";
    case Action::Kind::kSendPath: return "send_path";
    case Action::Kind::kHold: return "hold";
    case Action::Kind::kRetraceHome: return "retrace_home";
    case Action::Kind::kMissionDone: return "mission_done";
    case Action::Kind::kMissionAborted: return "mission_aborted";
  }
  return "unknown";
}

void Params::validate() const {
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(nonneg(exploration_time_s), "exploration_time_s", "must be finite and >= 0");
  require(positive(hole_coverage_time_s), "hole_coverage_time_s", "must be finite and > 0");
  require(positive(mission_time_budget_s), "mission_time_budget_s", "must be finite and > 0");
  require(nonneg(return_home_reserve_s), "return_home_reserve_s", "must be finite and >= 0");
  require(positive(homing_speed_mps), "homing_speed_mps", "must be finite and > 0");
  require(nonneg(home_radius_m), "home_radius_m", "must be finite and >= 0");
  require(nonneg(time_to_home_max_age_s), "time_to_home_max_age_s", "must be finite and >= 0");
  require(positive(hold_timeout_s), "hold_timeout_s", "must be finite and > 0");
  require(positive(planner_timeout_s), "planner_timeout_s", "must be finite and > 0");
  require(positive(planning_time_budget_s), "planning_time_budget_s", "must be finite and > 0");
  require(planning_time_budget_s < planner_timeout_s, "planning_time_budget_s",
          "must be < planner_timeout_s (the planner needs time to answer)");
  require(nonneg(plan_retry_delay_s), "plan_retry_delay_s", "must be finite and >= 0");
  require(nonneg(map_not_ready_timeout_s), "map_not_ready_timeout_s", "must be finite and >= 0");
  require(max_consecutive_failures >= 1, "max_consecutive_failures", "must be >= 1");
  require(std::isfinite(path_timeout_factor) && path_timeout_factor >= 1.0, "path_timeout_factor",
          "must be finite and >= 1");
  require(nonneg(path_timeout_margin_s), "path_timeout_margin_s", "must be finite and >= 0");
  require(std::isfinite(inspected_share_complete) && inspected_share_complete > 0.0 &&
              inspected_share_complete <= 1.0,
          "inspected_share_complete", "must be in (0, 1]");
  require(max_inspection_passes >= 1, "max_inspection_passes", "must be >= 1");
  require(nonneg(min_inspection_pass_gain) && min_inspection_pass_gain <= 1.0, "min_inspection_pass_gain",
          "must be in [0, 1]");
  require(nonneg(reopen_face_growth), "reopen_face_growth", "must be finite and >= 0");
  require(nonneg(min_sweep_time_s), "min_sweep_time_s", "must be finite and >= 0");
  require(max_timeline_entries >= 1, "max_timeline_entries", "must be >= 1");
  require(nonneg(mesh_wait_s), "mesh_wait_s", "must be finite and >= 0");
}

MissionStateMachine::MissionStateMachine(Params params) : params_(params) {
  params_.validate();
  retry_not_before_s_ = kNever;
}

// ---------------------------------------------------------------------------------------------
// Persistence

MissionCheckpoint MissionStateMachine::checkpoint() const {
  MissionCheckpoint c;
  c.taken_at_s = last_now_s_;
  c.start_time_s = start_time_s_;
  c.home = home_;
  c.behaviour = behaviour_;
  c.paused = paused_;
  c.active_semantic = active_semantic_;
  c.exploration_elapsed_s = exploration_elapsed_s_;
  c.next_id = next_id_;
  c.use_retrace = use_retrace_;
  for (const auto& [id, r] : semantics_)
    c.semantics.push_back({r.status, r.hole_time_this_round_s, r.faces_when_finished, r.share_before_tour, r.deferred,
                           r.sweeping, r.tours_later, r.final_swept, r.holes_timed_out, r.residual_hole_passes});
  for (const auto& [id, sighting] : sighted_)
    if (!semantics_.count(id)) c.sightings.push_back({id, sighting.points, sighting.given_up});
  c.timeline = timeline_;
  c.counters = counters_;
  c.end_reason = end_reason_;
  return c;
}

void MissionStateMachine::restore(double now_s, const MissionCheckpoint& c) {
  const auto check = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("mission checkpoint: " + what);
  };
  const auto finite = [](double v) { return std::isfinite(v); };
  check(!started_, "the mission has already started here");
  check(finite(now_s), "time is not finite");
  check(finite(c.start_time_s) && finite(c.taken_at_s) && c.taken_at_s >= c.start_time_s,
        "taken_at_s must be finite and not before start_time_s");
  // Mission time is the clock's: a checkpoint from the future belongs to another run (a restarted
  // simulation) whose times mean nothing here.
  check(now_s >= c.taken_at_s, "taken at " + std::to_string(c.taken_at_s) + " s, after now (" + std::to_string(now_s) +
                                   " s): another clock or run");
  check(finite(c.home.x) && finite(c.home.y) && finite(c.home.z), "home is not finite");
  check(c.behaviour != Mode::kIdle && c.behaviour != Mode::kPaused && c.behaviour != Mode::kHold &&
            static_cast<int>(c.behaviour) <= static_cast<int>(Mode::kAborted),
        "behaviour must be a mission behaviour");
  check(finite(c.exploration_elapsed_s) && c.exploration_elapsed_s >= 0, "exploration_elapsed_s must be >= 0");
  check(c.next_id >= 1, "next_id must be >= 1");
  std::map<SemanticId, SemanticRecord> semantics;
  for (const auto& s : c.semantics) {
    const std::string which = "semantic " + std::to_string(s.status.id) + ": ";
    check(s.status.id != 0 && semantics.count(s.status.id) == 0, which + "id must be unique and non-zero");
    check(static_cast<int>(s.status.phase) <= static_cast<int>(SemanticPhase::kInspected), which + "unknown phase");
    check(finite(s.status.centroid.x) && finite(s.status.centroid.y) && finite(s.status.centroid.z),
          which + "centroid is not finite");
    check(finite(s.status.inspected_share) && s.status.inspected_share >= 0 && s.status.inspected_share <= 1,
          which + "inspected_share must be in [0, 1]");
    for (double t : {s.status.hole_coverage_time_s, s.status.inspection_time_s, s.hole_time_this_round_s})
      check(finite(t) && t >= 0, which + "times must be >= 0");
    check(finite(s.share_before_tour), which + "share_before_tour is not finite");
    semantics[s.status.id] = SemanticRecord{s.status,
                                            s.hole_time_this_round_s,
                                            s.faces_when_finished,
                                            s.share_before_tour,
                                            s.deferred,
                                            s.sweeping,
                                            s.tours_later,
                                            s.final_swept,
                                            s.holes_timed_out,
                                            s.residual_hole_passes};
  }
  std::map<SemanticId, Sighting> sighted;
  for (const auto& s : c.sightings) {
    check(s.id != 0 && sighted.count(s.id) == 0 && semantics.count(s.id) == 0,
          "sighting " + std::to_string(s.id) + ": id must be unique, non-zero and without a mesh");
    sighted[s.id] = Sighting{s.points, s.given_up};
  }
  check(!isSemanticBehaviour(c.behaviour) || semantics.count(c.active_semantic) == 1,
        "the active semantic " + std::to_string(c.active_semantic) + " is not among the semantics");
  for (const auto& m : c.timeline) check(finite(m.time_s) && m.time_s <= c.taken_at_s, "timeline entry after taken_at_s");

  started_ = true;
  start_time_s_ = c.start_time_s;
  home_ = c.home;
  behaviour_ = c.behaviour;
  paused_ = c.paused;
  active_semantic_ = c.active_semantic;
  exploration_elapsed_s_ = c.exploration_elapsed_s;
  next_id_ = c.next_id;
  use_retrace_ = c.use_retrace;
  semantics_ = std::move(semantics);
  sighted_ = std::move(sighted);
  timeline_ = c.timeline;
  counters_ = c.counters;
  end_reason_ = c.end_reason;
  if (!timeline_.empty()) {
    last_recorded_mode_ = timeline_.back().mode;
    last_recorded_semantic_ = timeline_.back().semantic;
  }
  // What was in flight died with the old instance; the services prove themselves again.
  outstanding_.reset();
  path_.reset();
  consecutive_failures_ = 0;
  last_failure_.clear();
  fallback_failures_ = 0;
  map_not_ready_since_s_.reset();
  retry_not_before_s_ = now_s;
  for (auto& h : services_) h = ServiceHealth{true, true, now_s};
  last_now_s_ = now_s;
  have_time_ = true;
  last_event_ = "supervisor restarted";
  recordMode(now_s, "supervisor restarted: resuming " + std::string(toString(behaviour_)));
}

// ---------------------------------------------------------------------------------------------
// Queries

Mode MissionStateMachine::mode() const {
  if (behaviour_ == Mode::kIdle || isTerminal(behaviour_)) return behaviour_;
  if (paused_) return Mode::kPaused;
  // Return home keeps going without the planner or the map: it can retrace known free space.
  if (behaviour_ != Mode::kReturnHome && anyServiceLost()) return Mode::kHold;
  return behaviour_;
}

bool MissionStateMachine::anyServiceLost() const {
  return std::any_of(services_.begin(), services_.end(), [](const ServiceHealth& h) { return h.lost; });
}

bool MissionStateMachine::wantsHoleCoverage(const SemanticRecord& record) const {
  const SemanticStatus& s = record.status;
  return s.phase == SemanticPhase::kDetected && s.faces >= params_.min_semantic_faces &&
         s.holes >= params_.min_holes_for_coverage;
}

bool MissionStateMachine::wantsInspection(const SemanticRecord& record) const {
  const SemanticStatus& s = record.status;
  return (s.phase == SemanticPhase::kDetected || s.phase == SemanticPhase::kHolesDone) &&
         s.faces >= params_.min_semantic_faces && s.inspected_share < params_.inspected_share_complete;
}

bool MissionStateMachine::hasPendingSemanticWork() const {
  return std::any_of(semantics_.begin(), semantics_.end(), [this](const auto& entry) {
    return wantsHoleCoverage(entry.second) || wantsInspection(entry.second);
  });
}

std::vector<SemanticId> MissionStateMachine::awaitedMeshes() const {
  std::vector<SemanticId> ids;
  for (const auto& [id, sighting] : sighted_)
    if (!sighting.given_up && sighting.points >= params_.min_sighted_points && !semantics_.count(id)) ids.push_back(id);
  return ids;
}

std::optional<SemanticId> MissionStateMachine::closest(bool for_hole_coverage) const {
  std::optional<SemanticId> best;
  double best_distance = std::numeric_limits<double>::infinity();
  const Vec3 from = robot_.value_or(home_);
  for (const auto& [id, record] : semantics_) {
    const bool wanted = for_hole_coverage ? wantsHoleCoverage(record) : wantsInspection(record);
    if (!wanted) continue;
    // Deferred semantics come after all others.
    const double d = distance(from, record.status.centroid) + (record.deferred || record.tours_later ? 1e9 : 0.0);
    if (d < best_distance) {  // strict: ties go to the lower id
      best_distance = d;
      best = id;
    }
  }
  return best;
}

double MissionStateMachine::timeToHomeS() const {
  if (!started_) return 0.0;
  // The straight line is a lower bound of any path home; a fresh planner estimate refines it.
  double estimate = distance(robot_.value_or(home_), home_) / params_.homing_speed_mps;
  if (planner_time_to_home_ && last_now_s_ - planner_time_to_home_->second <= params_.time_to_home_max_age_s) {
    estimate = std::max(estimate, planner_time_to_home_->first);
  }
  return estimate;
}

double MissionStateMachine::missionTimeLeftS() const {
  if (!started_) return params_.mission_time_budget_s;
  return params_.mission_time_budget_s - (last_now_s_ - start_time_s_);
}

double MissionStateMachine::behaviourTimeLeftS() const {
  switch (behaviour_) {
    case Mode::kExploration: return std::max(0.0, params_.exploration_time_s - exploration_elapsed_s_);
    case Mode::kHoleCoverage: {
      const auto it = semantics_.find(active_semantic_);
      const double used = it == semantics_.end() ? 0.0 : it->second.hole_time_this_round_s;
      return std::max(0.0, params_.hole_coverage_time_s - used);
    }
    case Mode::kInspection:
      return std::max(0.0, missionTimeLeftS() - timeToHomeS() - params_.return_home_reserve_s);
    case Mode::kReturnHome: return std::max(0.0, missionTimeLeftS());
    default: return 0.0;
  }
}

bool MissionStateMachine::matchesCurrent(Behaviour behaviour, SemanticId semantic) const {
  const Mode m = mode();
  if (m == Mode::kPaused || m == Mode::kHold || path_) return false;
  const auto current = behaviourOf(behaviour_);
  if (!current || *current != behaviour) return false;
  return !isSemanticBehaviour(behaviour_) || semantic == active_semantic_;
}

MissionStatus MissionStateMachine::status() const {
  MissionStatus s;
  s.mode = mode();
  s.resume_mode = behaviour_;
  s.active_semantic = isSemanticBehaviour(behaviour_) ? active_semantic_ : 0;
  s.mission_time_s = started_ ? last_now_s_ - start_time_s_ : 0.0;
  s.mission_time_left_s = missionTimeLeftS();
  s.time_to_home_s = timeToHomeS();
  s.behaviour_time_left_s = behaviourTimeLeftS();
  s.consecutive_failures = consecutive_failures_;
  s.plan_outstanding = outstanding_.has_value();
  s.path_active = path_.has_value();
  for (std::size_t i = 0; i < kServiceCount; ++i) s.service_alive[i] = !services_[i].lost;
  s.semantics.reserve(semantics_.size());
  for (const auto& entry : semantics_) s.semantics.push_back(entry.second.status);
  s.counters = counters_;
  s.end_reason = end_reason_;
  s.last_event = last_event_;
  std::ostringstream detail;
  detail << toString(s.mode);
  if (s.active_semantic != 0) detail << " semantic " << s.active_semantic;
  if (started_) {
    detail << ", " << seconds(s.behaviour_time_left_s) << " left in behaviour, " << seconds(s.mission_time_left_s)
           << " left in mission";
  }
  if (!last_event_.empty()) detail << "; last: " << last_event_;
  s.detail = detail.str();
  return s;
}

// ---------------------------------------------------------------------------------------------
// Step plumbing

bool MissionStateMachine::begin(double now_s, StepResult& out) {
  if (!std::isfinite(now_s) || (have_time_ && now_s < last_now_s_)) {
    ++counters_.rejected_inputs;
    out.accepted = false;
    out.rejection = !std::isfinite(now_s) ? "time is not finite" : "time went backwards";
    return false;
  }
  const double dt = have_time_ ? now_s - last_now_s_ : 0.0;
  // Behaviour timers run only while the behaviour is actually being executed (not paused / hold).
  switch (mode()) {
    case Mode::kExploration: exploration_elapsed_s_ += dt; break;
    case Mode::kHoleCoverage: {
      auto& record = semantics_.at(active_semantic_);
      record.status.hole_coverage_time_s += dt;
      record.hole_time_this_round_s += dt;
      break;
    }
    case Mode::kInspection: semantics_.at(active_semantic_).status.inspection_time_s += dt; break;
    default: break;
  }
  last_now_s_ = now_s;
  have_time_ = true;
  return true;
}

StepResult MissionStateMachine::finish(double now_s, StepResult out) {
  checkTimers(now_s, out);
  drive(now_s, out);
  recordMode(now_s, last_event_);  // safety net; transitions record their own reason first
  return out;
}

StepResult MissionStateMachine::reject(double now_s, StepResult out, std::string reason) {
  ++counters_.rejected_inputs;
  out.accepted = false;
  out.rejection = std::move(reason);
  return finish(now_s, std::move(out));
}

void MissionStateMachine::recordMode(double now_s, const std::string& reason) {
  const Mode m = mode();
  const SemanticId semantic = isSemanticBehaviour(behaviour_) && !isTerminal(m) ? active_semantic_ : 0;
  if (!timeline_.empty() && m == last_recorded_mode_ && semantic == last_recorded_semantic_) return;
  if (timeline_.empty() && m == Mode::kIdle) return;
  timeline_.push_back(ModeChange{now_s, m, semantic, reason});
  last_recorded_mode_ = m;
  last_recorded_semantic_ = semantic;
  if (timeline_.size() > params_.max_timeline_entries) {
    timeline_.erase(timeline_.begin());
    ++counters_.dropped_timeline_entries;
  }
}

void MissionStateMachine::hold(StepResult& out, const std::string& reason) {
  if (!out.actions.empty() && out.actions.back().kind == Action::Kind::kHold) return;
  Action a;
  a.kind = Action::Kind::kHold;
  a.reason = reason;
  out.actions.push_back(std::move(a));
}

void MissionStateMachine::abandonPath(StepResult& out, const std::string& reason) {
  if (!path_) return;
  path_.reset();
  hold(out, reason);
}

void MissionStateMachine::countFailure(double now_s, const std::string& reason) {
  ++consecutive_failures_;
  last_failure_ = reason;
  ++counters_.plan_failures;
  retry_not_before_s_ = now_s + params_.plan_retry_delay_s;
  last_event_ = reason + " (failure " + std::to_string(consecutive_failures_) + " of " +
                std::to_string(params_.max_consecutive_failures) + ")";
}

void MissionStateMachine::requestPlan(double now_s, Behaviour behaviour, SemanticId semantic, StepResult& out) {
  Action a;
  a.kind = Action::Kind::kRequestPlan;
  a.plan.request_id = next_id_++;
  a.plan.behaviour = behaviour;
  a.plan.semantic = semantic;
  a.plan.planning_time_budget_s = params_.planning_time_budget_s;
  a.plan.behaviour_time_left_s = behaviourTimeLeftS();
  a.plan.mission_time_left_s = std::max(0.0, missionTimeLeftS());
  if (behaviour == Behaviour::kInspection) {
    const SemanticRecord& record = semantics_.at(semantic);
    if (record.sweeping) a.plan.effort = record.status.sweeps;
  }
  outstanding_ = Outstanding{a.plan.request_id, behaviour, semantic, now_s};
  ++counters_.plan_requests;
  out.actions.push_back(std::move(a));
}

// ---------------------------------------------------------------------------------------------
// Transitions

void MissionStateMachine::setBehaviour(double now_s, Mode behaviour, SemanticId semantic, const std::string& reason) {
  behaviour_ = behaviour;
  active_semantic_ = semantic;
  mesh_wait_.reset();
  consecutive_failures_ = 0;
  last_failure_.clear();
  retry_not_before_s_ = kNever;
  map_not_ready_since_s_.reset();
  recordMode(now_s, reason);
}

void MissionStateMachine::chooseNext(double now_s, const std::string& reason) {
  // Algorithm 1 first (semantics with holes, closest first), then Algorithm 2 (closest
  // uninspected), then back to exploration with a fresh T_e.
  if (const auto id = closest(true)) {
    auto& record = semantics_.at(*id);
    record.status.phase = SemanticPhase::kHoleCoverage;
    record.status.last_reason = "hole coverage started";
    setBehaviour(now_s, Mode::kHoleCoverage, *id, reason);
    return;
  }
  if (const auto id = closest(false)) {
    auto& record = semantics_.at(*id);
    record.status.phase = SemanticPhase::kInspection;
    record.status.last_reason = "inspection started";
    record.status.inspection_passes = 0;
    record.share_before_tour = record.status.inspected_share;
    record.tours_later = false;
    setBehaviour(now_s, Mode::kInspection, *id, reason);
    return;
  }
  exploration_elapsed_s_ = 0.0;
  setBehaviour(now_s, Mode::kExploration, 0, reason);
}

void MissionStateMachine::finishExploration(double now_s, StepResult& out, const std::string& reason) {
  if (hasPendingSemanticWork()) {
    chooseNext(now_s, reason);
    return;
  }
  // Semantics mapping has seen but meshing has not reported yet would be left behind: hover for
  // their meshes, once, up to mesh_wait_s (stepBehaviour comes back here while it lasts).
  std::string unmeshed;
  if (const auto awaited = awaitedMeshes(); !awaited.empty() && params_.mesh_wait_s > 0.0) {
    if (mesh_wait_ && now_s - mesh_wait_->since_s < params_.mesh_wait_s) return;  // every tick while it lasts
    std::string ids;
    for (const SemanticId id : awaited)
      ids +=
          (ids.empty() ? "" : ", ") + std::to_string(id) + " (" + std::to_string(sighted_.at(id).points) + " points)";
    if (!mesh_wait_) {
      mesh_wait_ = MeshWait{now_s, reason};
      last_event_ = reason + "; waiting up to " + seconds(params_.mesh_wait_s) + " for the meshes of semantics " + ids +
                    " seen by mapping";
      hold(out, last_event_);
      return;
    }
    for (const SemanticId id : awaited) sighted_.at(id).given_up = true;
    unmeshed =
        "; no mesh within mesh_wait_s " + seconds(params_.mesh_wait_s) + " of semantics " + ids + " seen by mapping";
  }
  if (const auto sweep = sweepCandidate()) {  // (a new behaviour ends the wait)
    startSweep(now_s, *sweep, reason + unmeshed);
  } else {
    std::string why = "nothing left to explore or inspect (" + reason + ")" + belowTargetSummary() + unmeshed;
    if (sweepCandidate(/*ignore_time=*/true))
      why += "; no time for another sweep (" + seconds(std::max(0.0, spareTimeS())) +
             " to spare before the return home, min_sweep_time_s " + seconds(params_.min_sweep_time_s) + ")";
    enterReturnHome(now_s, out, why);
  }
}

std::optional<MissionStateMachine::Sweep> MissionStateMachine::sweepCandidate(bool ignore_time) const {
  if (!ignore_time && spareTimeS() < params_.min_sweep_time_s) return std::nullopt;
  const Vec3 from = robot_.value_or(home_);
  // Hole coverage rounds again come first, closest first: a semantic whose T_hc ran out with
  // holes left may be missing surface its inspected share cannot show (the share is of the mesh),
  // and the grown map may now allow views into them. Then the residual sweeps of the semantics
  // below target: fewest sweeps, then the closest, so every semantic gets its first before any its
  // second. Then the final sweep, closest first.
  std::optional<Sweep> holes, residual, final;
  double holes_cost = std::numeric_limits<double>::infinity(), residual_cost = holes_cost, final_cost = holes_cost;
  for (const auto& [id, record] : semantics_) {
    const SemanticStatus& s = record.status;
    // A semantic back from its last hole round may have nothing left to inspect: kHolesDone.
    const bool done = s.phase == SemanticPhase::kInspected || s.phase == SemanticPhase::kHolesDone;
    if (!done || s.faces < params_.min_semantic_faces) continue;
    const double d = distance(from, s.centroid);
    if (record.holes_timed_out && s.holes >= params_.min_holes_for_coverage &&
        record.residual_hole_passes < params_.max_residual_hole_passes && d < holes_cost) {
      holes_cost = d;
      holes = Sweep{id, Sweep::Kind::kHoles};
    }
    if (s.inspected_share < params_.inspected_share_complete && s.sweeps < params_.max_residual_sweeps) {
      if (d + 1e9 * s.sweeps < residual_cost) {
        residual_cost = d + 1e9 * s.sweeps;
        residual = Sweep{id, Sweep::Kind::kResidual};
      }
    } else if (params_.final_sweep && !record.final_swept && s.inspected_share < 1.0 && d < final_cost) {
      final_cost = d;
      final = Sweep{id, Sweep::Kind::kFinal};
    }
  }
  return holes ? holes : residual ? residual : final;
}

void MissionStateMachine::startSweep(double now_s, Sweep sweep, const std::string& reason) {
  SemanticRecord& record = semantics_.at(sweep.id);
  SemanticStatus& s = record.status;
  if (sweep.kind == Sweep::Kind::kHoles) {
    record.holes_timed_out = false;
    ++record.residual_hole_passes;
    record.hole_time_this_round_s = 0.0;
    s.phase = SemanticPhase::kHoleCoverage;
    s.last_reason = "hole coverage again (" + std::to_string(record.residual_hole_passes) + " of " +
                    std::to_string(params_.max_residual_hole_passes) + "): " + std::to_string(s.holes) +
                    " holes left when T_hc ran out";
    setBehaviour(now_s, Mode::kHoleCoverage, sweep.id,
                 reason + "; semantic " + std::to_string(sweep.id) + " " + s.last_reason);
    return;
  }
  record.sweeping = true;
  const bool final = sweep.kind == Sweep::Kind::kFinal;
  record.final_swept = record.final_swept || final;
  ++s.sweeps;
  s.phase = SemanticPhase::kInspection;
  s.inspection_passes = 0;
  record.share_before_tour = s.inspected_share;
  if (final) {
    s.last_reason = "final sweep: " + percent(s.inspected_share) + " inspected";
  } else {
    s.last_reason = "residual sweep " + std::to_string(s.sweeps) + " of " +
                    std::to_string(params_.max_residual_sweeps) + ": " + percent(s.inspected_share) +
                    " inspected, below the target " + percent(params_.inspected_share_complete);
  }
  setBehaviour(now_s, Mode::kInspection, sweep.id,
               reason + "; semantic " + std::to_string(sweep.id) + " " + s.last_reason);
}

double MissionStateMachine::roundTarget(const SemanticRecord& record) const {
  return record.sweeping && record.final_swept ? 1.0 : params_.inspected_share_complete;
}

double MissionStateMachine::spareTimeS() const {
  return missionTimeLeftS() - timeToHomeS() - params_.return_home_reserve_s;
}

std::optional<std::string> MissionStateMachine::deferTours(SemanticId id) const {
  // Inspection time per inspected face so far: a rough price of the faces still to inspect.
  double spent_s = 0.0, faces_done = 0.0, waiting_faces = 0.0;
  for (const auto& [other, record] : semantics_) {
    const SemanticStatus& s = record.status;
    spent_s += s.inspection_time_s;
    faces_done += s.inspected_share * s.faces;
    if (other != id && wantsInspection(record) && !record.tours_later) waiting_faces += (1.0 - s.inspected_share) * s.faces;
  }
  if (waiting_faces <= 0.0 || faces_done <= 0.0) return std::nullopt;
  const SemanticStatus& s = semantics_.at(id).status;
  const double per_face_s = spent_s / faces_done;
  const double need_s = per_face_s * (waiting_faces + (1.0 - s.inspected_share) * s.faces);
  if (spareTimeS() >= need_s) return std::nullopt;
  return "another tour waits for the other semantics' first: " + seconds(std::max(0.0, spareTimeS())) +
         " to spare, about " + seconds(need_s) + " needed for them and it";
}

std::string MissionStateMachine::belowTargetSummary() const {
  std::string out;
  for (const auto& [id, record] : semantics_) {
    const SemanticStatus& s = record.status;
    if (s.faces < params_.min_semantic_faces || s.inspected_share >= params_.inspected_share_complete) continue;
    out += out.empty() ? "; below target: " : "; ";
    out += "semantic " + std::to_string(id) + " at " + percent(s.inspected_share) + " after " +
           std::to_string(s.sweeps - (record.final_swept ? 1 : 0)) + " residual sweeps" +
           (record.final_swept ? " and the final sweep, " : ", ");
    if (s.unreachable_faces > 0) {
      out += std::to_string(s.unreachable_faces) + " of " + std::to_string(s.faces) +
             " faces judged unreachable (no collision-free viewpoint within l_max and theta_max inspects them)";
    } else {
      out += "no face judged unreachable";
    }
    if (!s.last_reason.empty()) out += "; its last step: " + s.last_reason;
  }
  return out;
}

void MissionStateMachine::finishSemanticPhase(double now_s, SemanticPhase phase, const std::string& reason) {
  auto& record = semantics_.at(active_semantic_);
  record.status.phase = phase;
  record.status.last_reason = reason;
  record.faces_when_finished = record.status.faces;
  record.sweeping = false;
  settle(record);
  last_event_ = "semantic " + std::to_string(active_semantic_) + ": " + reason;
  chooseNext(now_s, last_event_);
}

void MissionStateMachine::finishInspectionTour(double now_s) {
  auto& record = semantics_.at(active_semantic_);
  SemanticStatus& s = record.status;
  const double gain = s.inspected_share - record.share_before_tour;
  record.share_before_tour = s.inspected_share;
  ++s.inspection_passes;
  const bool holes_waiting = closest(true).has_value();  // Algorithm 2: new holes come first
  if (s.inspected_share < roundTarget(record) && s.inspection_passes < params_.max_inspection_passes &&
      gain >= params_.min_inspection_pass_gain && !holes_waiting) {
    if (const auto why = deferTours(active_semantic_)) {
      record.tours_later = true;
      finishSemanticPhase(now_s, SemanticPhase::kHolesDone, *why);
      return;
    }
    s.last_reason = "inspection tour " + std::to_string(s.inspection_passes) + " flown, another for the faces left";
    last_event_ = "semantic " + std::to_string(active_semantic_) + ": " + s.last_reason;
    return;  // the next drive requests the next tour
  }
  std::string why = "inspection tour flown";
  if (s.inspection_passes > 1) why = std::to_string(s.inspection_passes) + " inspection tours flown";
  if (gain < params_.min_inspection_pass_gain && s.inspected_share < params_.inspected_share_complete)
    why += " (the last gained " + std::to_string(static_cast<int>(std::lround(100 * gain))) + " %)";
  finishSemanticPhase(now_s, SemanticPhase::kInspected, why);
}

void MissionStateMachine::settle(SemanticRecord& record) const {
  SemanticStatus& s = record.status;
  if ((s.phase == SemanticPhase::kDetected || s.phase == SemanticPhase::kHolesDone) &&
      s.inspected_share >= params_.inspected_share_complete && !wantsHoleCoverage(record)) {
    s.phase = SemanticPhase::kInspected;
    s.last_reason = "inspected share reached without a dedicated tour";
    record.faces_when_finished = s.faces;
  }
}

void MissionStateMachine::enterReturnHome(double now_s, StepResult& out, const std::string& reason) {
  abandonPath(out, "return home: " + reason);
  if (isSemanticBehaviour(behaviour_)) {
    semantics_.at(active_semantic_).status.last_reason = "interrupted by return home";
  }
  paused_ = false;
  use_retrace_ = false;
  fallback_failures_ = 0;
  end_reason_ = reason;
  last_event_ = "return home: " + reason;
  setBehaviour(now_s, Mode::kReturnHome, 0, reason);
}

void MissionStateMachine::finishMission(double now_s, StepResult& out, const std::string& reason) {
  path_.reset();
  paused_ = false;
  end_reason_ = end_reason_.empty() ? reason : reason + " (returned because: " + end_reason_ + ")";
  last_event_ = reason;
  setBehaviour(now_s, Mode::kDone, 0, reason);
  Action a;
  a.kind = Action::Kind::kMissionDone;
  a.reason = end_reason_;
  out.actions.push_back(std::move(a));
}

void MissionStateMachine::abortMission(double now_s, StepResult& out, const std::string& reason) {
  path_.reset();
  hold(out, reason);
  paused_ = false;
  end_reason_ = reason;
  last_event_ = reason;
  setBehaviour(now_s, Mode::kAborted, 0, reason);
  Action a;
  a.kind = Action::Kind::kMissionAborted;
  a.reason = reason;
  out.actions.push_back(std::move(a));
}

// ---------------------------------------------------------------------------------------------
// Time-driven checks and the driver

void MissionStateMachine::checkTimers(double now_s, StepResult& out) {
  if (!started_ || isTerminal(behaviour_)) return;

  if (outstanding_ && now_s - outstanding_->sent_at_s >= params_.planner_timeout_s) {
    const bool relevant = matchesCurrent(outstanding_->behaviour, outstanding_->semantic);
    const std::uint64_t id = outstanding_->id;
    outstanding_.reset();
    ++counters_.planner_timeouts;
    if (relevant) {
      countFailure(now_s, "planner timeout: no result for request " + std::to_string(id) + " within " +
                               seconds(params_.planner_timeout_s));
    }
  }

  if (path_ && now_s >= path_->deadline_s) {
    ++counters_.path_timeouts;
    const bool retrace = path_->retrace;
    const std::string reason = "path " + std::to_string(path_->id) + " not completed in time";
    abandonPath(out, reason);
    if (retrace) {
      ++fallback_failures_;
      retry_not_before_s_ = now_s + params_.plan_retry_delay_s;
      last_event_ = reason;
      if (fallback_failures_ >= params_.max_consecutive_failures) {
        abortMission(now_s, out, "return-home fallback failed " + std::to_string(fallback_failures_) + " times");
        return;
      }
    } else {
      countFailure(now_s, reason);
    }
  }

  if (isWorking(behaviour_)) {
    for (std::size_t i = 0; i < kServiceCount; ++i) {
      const ServiceHealth& h = services_[i];
      if (h.lost && now_s - h.lost_since_s >= params_.hold_timeout_s) {
        enterReturnHome(now_s, out,
                          std::string(toString(static_cast<Service>(i))) + " heartbeat lost for more than " +
                              seconds(params_.hold_timeout_s));
        break;
      }
    }
  }

  if (isWorking(behaviour_)) {
    const double left = missionTimeLeftS();
    const double to_home = timeToHomeS();
    if (left <= to_home + params_.return_home_reserve_s) {
      enterReturnHome(now_s, out,
                        "time budget: " + seconds(left) + " left <= " + seconds(to_home) + " to home + " +
                            seconds(params_.return_home_reserve_s) + " reserve");
    }
  }
}

void MissionStateMachine::drive(double now_s, StepResult& out) {
  // Transitions that need no outside answer chain within one call; the bound only guards bugs.
  for (int guard = 0; guard < 64; ++guard) {
    if (!started_ || isTerminal(behaviour_)) return;
    const Mode m = mode();
    if (m == Mode::kPaused || m == Mode::kHold) return;
    if (path_) return;  // budgets are checked between path segments, never mid-segment
    if (behaviour_ == Mode::kReturnHome) {
      driveReturnHome(now_s, out);
      return;
    }
    if (outstanding_) return;  // only one plan request outstanding
    if (!stepBehaviour(now_s, out)) return;
  }
}

bool MissionStateMachine::stepBehaviour(double now_s, StepResult& out) {
  const std::uint32_t max_failures = params_.max_consecutive_failures;
  // Built only when a behaviour is given up (this runs on every step). The last failure says why:
  // a robot that cannot reach the roadmap is not an unreachable face.
  const auto gaveUp = [this] {
    return "gave up after " + std::to_string(consecutive_failures_) + " consecutive failures" +
           (last_failure_.empty() ? "" : " (the last: " + last_failure_ + ")");
  };
  switch (behaviour_) {
    case Mode::kExploration:
      if (mesh_wait_) {  // exploration is done: waiting for meshes, or for the wait to end
        const std::string reason = mesh_wait_->reason;  // a copy: ending the wait destroys it
        finishExploration(now_s, out, reason);
        return !mesh_wait_;
      }
      if (consecutive_failures_ >= max_failures) {
        finishExploration(now_s, out, "exploration " + gaveUp());
        return true;
      }
      if (exploration_elapsed_s_ >= params_.exploration_time_s && hasPendingSemanticWork()) {
        chooseNext(now_s, "exploration time T_e elapsed");
        return true;
      }
      if (now_s < retry_not_before_s_) return false;  // after a failure
      requestPlan(now_s, Behaviour::kExploration, 0, out);
      return false;
    case Mode::kHoleCoverage: {
      const SemanticRecord& record = semantics_.at(active_semantic_);
      if (record.status.holes < params_.min_holes_for_coverage) {
        finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "no holes left");
        return true;
      }
      if (record.hole_time_this_round_s >= params_.hole_coverage_time_s) {
        semantics_.at(active_semantic_).holes_timed_out = true;  // another round may come at the end
        finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "hole coverage time T_hc spent");
        return true;
      }
      if (consecutive_failures_ >= max_failures) {
        finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "hole coverage " + gaveUp());
        return true;
      }
      if (now_s < retry_not_before_s_) return false;  // after a failure
      requestPlan(now_s, Behaviour::kHoleCoverage, active_semantic_, out);
      return false;
    }
    case Mode::kInspection: {
      const SemanticRecord& record = semantics_.at(active_semantic_);
      if (record.status.inspected_share >= roundTarget(record)) {
        finishSemanticPhase(now_s, SemanticPhase::kInspected, "inspected share reached");
        return true;
      }
      if (consecutive_failures_ >= max_failures) {
        // Once, the semantic waits for a retry after every other one (from elsewhere the planner
        // may well reach it); the second time it is given up.
        auto& r = semantics_.at(active_semantic_);
        if (r.sweeping) {
          finishSemanticPhase(now_s, SemanticPhase::kInspected, "residual sweep " + gaveUp());
        } else if (!r.deferred) {
          r.deferred = true;
          finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "inspection " + gaveUp() + ", retried last");
        } else {
          finishSemanticPhase(now_s, SemanticPhase::kInspected, "inspection " + gaveUp());
        }
        return true;
      }
      if (now_s < retry_not_before_s_) return false;  // after a failure
      requestPlan(now_s, Behaviour::kInspection, active_semantic_, out);
      return false;
    }
    default: return false;
  }
}

void MissionStateMachine::driveReturnHome(double now_s, StepResult& out) {
  if (robot_ && distance(*robot_, home_) <= params_.home_radius_m) {
    finishMission(now_s, out, "at home");
    return;
  }
  if (!use_retrace_ && consecutive_failures_ >= params_.max_consecutive_failures) {
    use_retrace_ = true;
    last_event_ = "return-home planning failed " + std::to_string(consecutive_failures_) +
                  " times; retracing known free space";
  }
  if (use_retrace_ || services_[static_cast<std::size_t>(Service::kPlanner)].lost) {
    // The first fallback goes at once; only a repeated one waits out the retry delay.
    if (fallback_failures_ > 0 && now_s < retry_not_before_s_) return;
    // The fallback does not need the planner, so it does not wait for an outstanding request.
    Action a;
    a.kind = Action::Kind::kRetraceHome;
    a.path_id = next_id_++;
    a.reason = use_retrace_ ? "return-home planning failed" : "planner heartbeat lost";
    path_ = ActivePath{a.path_id, Behaviour::kReturnHome, 0,
                       now_s + timeToHomeS() * params_.path_timeout_factor + params_.path_timeout_margin_s, true};
    ++counters_.paths_sent;
    out.actions.push_back(std::move(a));
    return;
  }
  if (outstanding_) return;
  if (now_s < retry_not_before_s_) return;
  requestPlan(now_s, Behaviour::kReturnHome, 0, out);
}

// ---------------------------------------------------------------------------------------------
// Events

StepResult MissionStateMachine::tick(double now_s) {
  StepResult out;
  if (!begin(now_s, out)) return out;
  return finish(now_s, std::move(out));
}

StepResult MissionStateMachine::onCommand(double now_s, Command command) {
  StepResult out;
  if (!begin(now_s, out)) return out;
  const bool running = started_ && !isTerminal(behaviour_);
  const std::string terminal_note =
      isTerminal(behaviour_) ? "mission is " + std::string(toString(behaviour_)) : "mission not started";
  switch (command) {
    case Command::kStart: {
      if (behaviour_ != Mode::kIdle) return reject(now_s, std::move(out), "start: mission already started");
      for (std::size_t i = 0; i < kServiceCount; ++i) {
        if (services_[i].lost) {
          return reject(now_s, std::move(out),
                        "start: " + std::string(toString(static_cast<Service>(i))) + " heartbeat not alive");
        }
      }
      if (!robot_) return reject(now_s, std::move(out), "start: no robot position yet (home unknown)");
      started_ = true;
      start_time_s_ = now_s;
      home_ = *robot_;
      exploration_elapsed_s_ = 0.0;
      last_event_ = "start command";
      setBehaviour(now_s, Mode::kExploration, 0, "start command");
      break;
    }
    case Command::kPause:
      if (!running) return reject(now_s, std::move(out), "pause: " + terminal_note);
      if (paused_) return reject(now_s, std::move(out), "pause: already paused");
      paused_ = true;
      abandonPath(out, "paused");
      hold(out, "paused");
      last_event_ = "pause command";
      recordMode(now_s, "pause command");
      break;
    case Command::kResume:
      if (!running) return reject(now_s, std::move(out), "resume: " + terminal_note);
      if (!paused_) return reject(now_s, std::move(out), "resume: not paused");
      paused_ = false;
      last_event_ = "resume command";
      recordMode(now_s, anyServiceLost() && behaviour_ != Mode::kReturnHome
                             ? "resume command, but a heartbeat is still lost"
                             : "resume command");
      break;
    case Command::kAbort:
      if (!running) return reject(now_s, std::move(out), "abort: " + terminal_note);
      abortMission(now_s, out, "abort command");
      break;
    case Command::kReturnHome:
      if (!running) return reject(now_s, std::move(out), "return_home: " + terminal_note);
      if (behaviour_ == Mode::kReturnHome) return reject(now_s, std::move(out), "return_home: already returning home");
      enterReturnHome(now_s, out, "return_home command");
      break;
    default: return reject(now_s, std::move(out), "unknown command");
  }
  return finish(now_s, std::move(out));
}

StepResult MissionStateMachine::onSemanticUpdate(double now_s, const SemanticUpdate& update) {
  StepResult out;
  if (!begin(now_s, out)) return out;
  if (update.id == 0) return reject(now_s, std::move(out), "semantic update: id 0 is reserved for 'none'");
  if (!finite(update.centroid)) return reject(now_s, std::move(out), "semantic update: centroid is not finite");
  if (!std::isfinite(update.inspected_share) || update.inspected_share < 0.0 || update.inspected_share > 1.0) {
    return reject(now_s, std::move(out), "semantic update: inspected share outside [0, 1]");
  }
  auto [it, inserted] = semantics_.try_emplace(update.id);
  SemanticRecord& record = it->second;
  SemanticStatus& s = record.status;
  if (inserted) {
    s.id = update.id;
    s.phase = SemanticPhase::kDetected;
    s.last_reason = "detected";
    last_event_ = "semantic " + std::to_string(update.id) + " detected";
  }
  s.centroid = update.centroid;
  s.holes = update.holes;
  s.faces = update.faces;
  s.inspected_share = update.inspected_share;
  const bool finished = s.phase == SemanticPhase::kHolesDone || s.phase == SemanticPhase::kInspected;
  const double reopen_at = static_cast<double>(record.faces_when_finished) * (1.0 + params_.reopen_face_growth);
  if (params_.reopen_face_growth > 0.0 && finished && record.faces_when_finished > 0 &&
      static_cast<double>(s.faces) >= reopen_at) {
    s.last_reason = "reopened: mesh grew from " + std::to_string(record.faces_when_finished) + " to " +
                    std::to_string(s.faces) + " faces";
    s.phase = SemanticPhase::kDetected;
    ++s.reopen_count;
    record.hole_time_this_round_s = 0.0;
    last_event_ = "semantic " + std::to_string(update.id) + " " + s.last_reason;
  }
  settle(record);
  return finish(now_s, std::move(out));
}

StepResult MissionStateMachine::onSemanticSighting(double now_s, const std::map<SemanticId, std::uint32_t>& points) {
  StepResult out;
  if (!begin(now_s, out)) return out;
  for (const auto& [id, n] : points)
    if (id != 0 && !semantics_.count(id)) sighted_[id].points += n;
  return finish(now_s, std::move(out));
}

StepResult MissionStateMachine::onRobotPosition(double now_s, const Vec3& position) {
  StepResult out;
  if (!begin(now_s, out)) return out;
  if (!finite(position)) return reject(now_s, std::move(out), "robot position is not finite");
  robot_ = position;
  return finish(now_s, std::move(out));
}

StepResult MissionStateMachine::onTimeToHomeEstimate(double now_s, double time_to_home_s) {
  StepResult out;
  if (!begin(now_s, out)) return out;
  if (!std::isfinite(time_to_home_s) || time_to_home_s < 0.0) {
    return reject(now_s, std::move(out), "time-to-home estimate must be finite and >= 0");
  }
  planner_time_to_home_ = std::make_pair(time_to_home_s, now_s);
  return finish(now_s, std::move(out));
}

StepResult MissionStateMachine::onHeartbeat(double now_s, Service service, Liveness liveness) {
  StepResult out;
  if (!begin(now_s, out)) return out;
  const auto index = static_cast<std::size_t>(service);
  if (index >= kServiceCount) return reject(now_s, std::move(out), "heartbeat: unknown service");
  if (liveness != Liveness::kAlive && liveness != Liveness::kLost) {
    return reject(now_s, std::move(out), "heartbeat: unknown liveness");
  }
  ServiceHealth& h = services_[index];
  const std::string name(toString(service));
  if (liveness == Liveness::kAlive) {
    h.seen_alive = true;
    if (h.lost) {
      h.lost = false;
      if (started_) last_event_ = name + " heartbeat back";
      recordMode(now_s, name + " heartbeat back");
    }
  } else if (!h.lost) {
    const bool was_flying = started_ && isWorking(mode());
    h.lost = true;
    h.lost_since_s = now_s;
    if (started_) last_event_ = name + " heartbeat lost";
    if (was_flying) {
      abandonPath(out, name + " heartbeat lost");
      hold(out, name + " heartbeat lost");
    }
    recordMode(now_s, name + " heartbeat lost");
  }
  return finish(now_s, std::move(out));
}

StepResult MissionStateMachine::onPlanResult(double now_s, const PlanResult& result) {
  StepResult out;
  if (!begin(now_s, out)) return out;
  if (static_cast<std::uint8_t>(result.status) > static_cast<std::uint8_t>(PlanStatus::kInvalid)) {
    return reject(now_s, std::move(out), "plan result: unknown status");
  }
  if (!outstanding_ || outstanding_->id != result.request_id) {
    ++counters_.stale_results;
    return reject(now_s, std::move(out),
                  "plan result: request " + std::to_string(result.request_id) + " is not outstanding");
  }
  const Outstanding request = *outstanding_;
  outstanding_.reset();
  if (std::isfinite(result.compute_time_s) && result.compute_time_s >= 0.0) {
    counters_.planner_compute_time_s += result.compute_time_s;
  }
  if (!matchesCurrent(request.behaviour, request.semantic)) {
    // Superseded (pause, hold, behaviour change): its path would start from a stale state.
    ++counters_.discarded_results;
    last_event_ = "discarded result of request " + std::to_string(request.id) + " (behaviour no longer active)";
    return finish(now_s, std::move(out));
  }
  std::string what = std::string(toString(request.behaviour)) + " plan " + std::string(toString(result.status));
  if (result.status != PlanStatus::kFound && !result.reason.empty())
    what += ": " + boundedText(result.reason, kMaxPlanReason);
  if (request.behaviour == Behaviour::kInspection &&
      (result.status == PlanStatus::kFound || result.status == PlanStatus::kNoGain)) {
    semantics_.at(request.semantic).status.unreachable_faces = result.residual_faces;
  }
  switch (result.status) {
    case PlanStatus::kFound: {
      if (!std::isfinite(result.path_cost_s) || result.path_cost_s < 0.0) {
        countFailure(now_s, "planner returned a path with an invalid cost");
        break;
      }
      ++counters_.plans_found;
      ++counters_.paths_sent;
      counters_.planned_path_cost_s += result.path_cost_s;
      map_not_ready_since_s_.reset();
      path_ = ActivePath{request.id, request.behaviour, request.semantic,
                         now_s + result.path_cost_s * params_.path_timeout_factor + params_.path_timeout_margin_s,
                         false};
      Action a;
      a.kind = Action::Kind::kSendPath;
      a.path_id = request.id;
      a.reason = what;
      out.actions.push_back(std::move(a));
      break;
    }
    case PlanStatus::kNoGain:
      switch (request.behaviour) {
        case Behaviour::kExploration: finishExploration(now_s, out, "exploration: no gain left"); break;
        case Behaviour::kHoleCoverage:
          finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "no admissible hole viewpoint (no_gain)");
          break;
        case Behaviour::kInspection:
          finishSemanticPhase(now_s, SemanticPhase::kInspected, "nothing left to inspect (no_gain)");
          break;
        case Behaviour::kReturnHome: finishMission(now_s, out, "planner reports already home"); break;
      }
      break;
    case PlanStatus::kNoPath:
      if (request.behaviour == Behaviour::kHoleCoverage) {
        finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "no reachable hole viewpoint (" + what + ")");
      } else {
        countFailure(now_s, what);
      }
      break;
    case PlanStatus::kMapNotReady:
      // Expected right after start: retry without counting until it lasts too long.
      if (!map_not_ready_since_s_) map_not_ready_since_s_ = now_s;
      if (now_s - *map_not_ready_since_s_ >= params_.map_not_ready_timeout_s) {
        countFailure(now_s, "map not ready for " + seconds(now_s - *map_not_ready_since_s_));
        map_not_ready_since_s_ = now_s;
      } else {
        retry_not_before_s_ = now_s + params_.plan_retry_delay_s;
        last_event_ = what;
      }
      break;
    case PlanStatus::kTimedOut:
    case PlanStatus::kInvalid: countFailure(now_s, what); break;
  }
  return finish(now_s, std::move(out));
}

StepResult MissionStateMachine::onPathProgress(double now_s, std::uint64_t path_id, PathProgress progress) {
  StepResult out;
  if (!begin(now_s, out)) return out;
  if (progress != PathProgress::kArrived && progress != PathProgress::kRejected) {
    return reject(now_s, std::move(out), "path progress: unknown value");
  }
  if (!path_ || path_->id != path_id) {
    ++counters_.stale_results;
    return reject(now_s, std::move(out), "path progress: path " + std::to_string(path_id) + " is not active");
  }
  const ActivePath path = *path_;
  path_.reset();
  if (progress == PathProgress::kArrived) {
    ++counters_.paths_arrived;
    if (path.behaviour == Behaviour::kReturnHome) {
      finishMission(now_s, out, "arrived home");
    } else {
      consecutive_failures_ = 0;
      last_failure_.clear();
      map_not_ready_since_s_.reset();
      if (path.behaviour == Behaviour::kInspection) finishInspectionTour(now_s);
    }
  } else {
    ++counters_.paths_rejected;
    const std::string reason = "vehicle rejected path " + std::to_string(path_id);
    if (path.retrace) {
      ++fallback_failures_;
      retry_not_before_s_ = now_s + params_.plan_retry_delay_s;
      last_event_ = reason;
      if (fallback_failures_ >= params_.max_consecutive_failures) {
        abortMission(now_s, out, "vehicle rejected the return-home fallback " + std::to_string(fallback_failures_) +
                                      " times");
      }
    } else {
      countFailure(now_s, reason);
    }
  }
  return finish(now_s, std::move(out));
}

}  // namespace swap::supervisor
