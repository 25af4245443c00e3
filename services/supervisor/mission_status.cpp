#include <sstream>

#include "supervisor/mission_state_machine.hpp"
#include "supervisor/text.hpp"

namespace swap::supervisor {

MissionStatus describe(const MissionState& m, Mode mode, const ServiceWatch& services, const PlanExchange& exchange,
                       const MissionBudget& budget, double now_s, const std::string& last_event) {
  const bool started = m.behaviour != Mode::kIdle;
  const bool semantic_behaviour = m.behaviour == Mode::kHoleCoverage || m.behaviour == Mode::kInspection;
  MissionStatus s;
  s.mode = mode;
  s.resume_mode = m.behaviour;
  s.active_semantic = semantic_behaviour ? m.active_semantic : 0;
  s.mission_time_s = started ? now_s - m.start_time_s : 0.0;
  s.mission_time_left_s = budget.missionTimeLeft(m, now_s);
  s.time_to_home_s = budget.timeToHome(m, now_s);
  s.behaviour_time_left_s = budget.behaviourTimeLeft(m, now_s);
  s.consecutive_failures = exchange.failures();
  s.plan_outstanding = exchange.outstanding().has_value();
  s.path_active = exchange.path().has_value();
  s.service_alive = services.alive();
  s.semantics.reserve(m.semantics.size());
  for (const auto& entry : m.semantics) s.semantics.push_back(entry.second.status);
  s.counters = m.counters;
  s.end_reason = m.end_reason;
  s.last_event = last_event;
  std::ostringstream detail;
  detail << toString(s.mode);
  if (s.active_semantic != 0) detail << " semantic " << s.active_semantic;
  if (started)
    detail << ", " << seconds(s.behaviour_time_left_s) << " left in behaviour, " << seconds(s.mission_time_left_s)
           << " left in mission";
  if (!last_event.empty()) detail << "; last: " << last_event;
  s.detail = detail.str();
  return s;
}

}  // namespace swap::supervisor
