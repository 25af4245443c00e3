#include "supervisor/mission_state.hpp"

#include <cmath>
#include <stdexcept>

#include "supervisor/text.hpp"

namespace swap::supervisor {
namespace {

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("mission checkpoint: " + what);
}
bool finite(double v) { return std::isfinite(v); }

}  // namespace

void MissionState::validate(double taken_at_s, double now_s) const {
  check(finite(now_s), "time is not finite");
  // Mission time is the clock's: a checkpoint from the future belongs to another run (a restarted
  // simulation) whose times mean nothing here.
  check(now_s >= taken_at_s, "taken at " + std::to_string(taken_at_s) + " s, after now (" + std::to_string(now_s) +
                                 " s): another clock or run");
  check(finite(start_time_s) && finite(taken_at_s) && taken_at_s >= start_time_s,
        "taken_at_s must be finite and not before start_time_s");
  check(finite(home), "home is not finite");
  check(behaviour != Mode::kIdle && behaviour != Mode::kPaused && behaviour != Mode::kHold &&
            static_cast<int>(behaviour) <= static_cast<int>(Mode::kAborted),
        "behaviour must be a mission behaviour");
  check(finite(exploration_elapsed_s) && exploration_elapsed_s >= 0, "exploration_elapsed_s must be >= 0");
  check(next_id >= 1, "next_id must be >= 1");
  for (const auto& [id, s] : semantics) {
    const std::string which = "semantic " + std::to_string(id) + ": ";
    check(id != 0 && s.status.id == id, which + "id must be unique and non-zero");
    check(static_cast<int>(s.status.phase) <= static_cast<int>(SemanticPhase::kInspected), which + "unknown phase");
    check(finite(s.status.centroid), which + "centroid is not finite");
    check(finite(s.status.inspected_share) && s.status.inspected_share >= 0 && s.status.inspected_share <= 1,
          which + "inspected_share must be in [0, 1]");
    for (double t : {s.status.hole_coverage_time_s, s.status.inspection_time_s, s.hole_time_this_round_s})
      check(finite(t) && t >= 0, which + "times must be >= 0");
    check(finite(s.share_before_tour), which + "share_before_tour is not finite");
  }
  for (const auto& [id, s] : sightings)
    check(id != 0 && semantics.count(id) == 0,
          "sighting " + std::to_string(id) + ": id must be unique, non-zero and without a mesh");
  check(!(behaviour == Mode::kHoleCoverage || behaviour == Mode::kInspection) || semantics.count(active_semantic) == 1,
        "the active semantic " + std::to_string(active_semantic) + " is not among the semantics");
  for (const auto& m : timeline.entries())
    check(finite(m.time_s) && m.time_s <= taken_at_s, "timeline entry after taken_at_s");
}

}  // namespace swap::supervisor
