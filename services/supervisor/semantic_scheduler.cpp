#include "supervisor/semantic_scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "supervisor/text.hpp"

namespace swap::supervisor {

bool SemanticScheduler::wantsHoleCoverage(const SemanticRecord& record) const {
  const SemanticStatus& s = record.status;
  return s.phase == SemanticPhase::kDetected && s.faces >= params_.min_semantic_faces &&
         s.holes >= params_.min_holes_for_coverage;
}

bool SemanticScheduler::wantsInspection(const SemanticRecord& record) const {
  const SemanticStatus& s = record.status;
  return (s.phase == SemanticPhase::kDetected || s.phase == SemanticPhase::kHolesDone) &&
         s.faces >= params_.min_semantic_faces && s.inspected_share < params_.inspected_share_complete;
}

bool SemanticScheduler::hasPendingWork(const MissionState& m) const {
  return std::any_of(m.semantics.begin(), m.semantics.end(), [this](const auto& entry) {
    return wantsHoleCoverage(entry.second) || wantsInspection(entry.second);
  });
}

std::vector<SemanticId> SemanticScheduler::awaitedMeshes(const MissionState& m) const {
  std::vector<SemanticId> ids;
  for (const auto& [id, sighting] : m.sightings)
    if (!sighting.given_up && sighting.points >= params_.min_sighted_points && !m.semantics.count(id))
      ids.push_back(id);
  return ids;
}

std::optional<SemanticId> SemanticScheduler::closest(const MissionState& m, const Vec3& from,
                                                     bool for_hole_coverage) const {
  std::optional<SemanticId> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const auto& [id, record] : m.semantics) {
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

bool SemanticScheduler::sweepsStillGain(const SemanticRecord& record) {
  const SemanticStatus& s = record.status;
  const bool gained = s.sweeps == 0 || s.inspected_share > record.share_at_sweep_start + 1e-9;
  const double open_faces = (1.0 - s.inspected_share) * s.faces;
  return gained && s.unreachable_faces + 0.5 < open_faces;
}

std::optional<Sweep> SemanticScheduler::sweepCandidate(const MissionState& m, const Vec3& from, SweepTime time,
                                                       bool ignore_time) const {
  if (!ignore_time && time.spare_s < params_.min_sweep_time_s) return std::nullopt;
  // Hole coverage rounds again come first, closest first: a semantic whose T_hc ran out with
  // holes left may be missing surface its inspected share cannot show (the share is of the mesh),
  // and the grown map may now allow views into them. Then the residual sweeps of the semantics
  // below target: fewest sweeps, then the closest, so every semantic gets its first before any its
  // second. Then the final sweep, closest first. Then, while much of the budget is left, further
  // residual sweeps of a semantic whose sweeps still gain: going home then would leave work.
  const bool sweep_on = params_.max_residual_sweeps > 0 &&
                        time.left_s > params_.sweep_on_while_budget_left * params_.mission_time_budget_s;
  std::optional<Sweep> holes, residual, final, further;
  double holes_cost = std::numeric_limits<double>::infinity(), residual_cost = holes_cost, final_cost = holes_cost,
         further_cost = holes_cost;
  for (const auto& [id, record] : m.semantics) {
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
    } else if (sweep_on && s.inspected_share < params_.inspected_share_complete && sweepsStillGain(record) &&
               d + 1e9 * s.sweeps < further_cost) {
      further_cost = d + 1e9 * s.sweeps;
      further = Sweep{id, Sweep::Kind::kResidual};
    }
  }
  return holes ? holes : residual ? residual : final ? final : further;
}

double SemanticScheduler::roundTarget(const SemanticRecord& record) const {
  return record.sweeping && record.final_swept ? 1.0 : params_.inspected_share_complete;
}

std::optional<std::string> SemanticScheduler::deferTours(const MissionState& m, SemanticId id, double spare_s) const {
  // Inspection time per inspected face so far: a rough price of the faces still to inspect.
  double spent_s = 0.0, faces_done = 0.0, waiting_faces = 0.0;
  for (const auto& [other, record] : m.semantics) {
    const SemanticStatus& s = record.status;
    spent_s += s.inspection_time_s;
    faces_done += s.inspected_share * s.faces;
    if (other != id && wantsInspection(record) && !record.tours_later)
      waiting_faces += (1.0 - s.inspected_share) * s.faces;
  }
  if (waiting_faces <= 0.0 || faces_done <= 0.0) return std::nullopt;
  const SemanticStatus& s = m.semantics.at(id).status;
  const double per_face_s = spent_s / faces_done;
  const double need_s = per_face_s * (waiting_faces + (1.0 - s.inspected_share) * s.faces);
  if (spare_s >= need_s) return std::nullopt;
  return "another tour waits for the other semantics' first: " + seconds(std::max(0.0, spare_s)) + " to spare, about " +
         seconds(need_s) + " needed for them and it";
}

std::string SemanticScheduler::belowTargetSummary(const MissionState& m) const {
  std::string out;
  for (const auto& [id, record] : m.semantics) {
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
    if (s.sweeps > 0 && s.inspected_share <= record.share_at_sweep_start + 1e-9)
      out += "; its last sweep inspected nothing more";
    if (!s.last_reason.empty()) out += "; its last step: " + s.last_reason;
  }
  return out;
}

void SemanticScheduler::settle(SemanticRecord& record) const {
  SemanticStatus& s = record.status;
  if ((s.phase == SemanticPhase::kDetected || s.phase == SemanticPhase::kHolesDone) &&
      s.inspected_share >= params_.inspected_share_complete && !wantsHoleCoverage(record)) {
    s.phase = SemanticPhase::kInspected;
    s.last_reason = "inspected share reached without a dedicated tour";
    record.faces_when_finished = s.faces;
  }
}

void SemanticScheduler::beginHoleCoverage(SemanticRecord& record) const {
  record.status.phase = SemanticPhase::kHoleCoverage;
  record.status.last_reason = "hole coverage started";
}

void SemanticScheduler::beginInspection(SemanticRecord& record) const {
  record.status.phase = SemanticPhase::kInspection;
  record.status.last_reason = "inspection started";
  record.status.inspection_passes = 0;
  record.share_before_tour = record.status.inspected_share;
  record.tours_later = false;
}

std::string SemanticScheduler::beginSweep(SemanticRecord& record, Sweep::Kind kind) const {
  SemanticStatus& s = record.status;
  if (kind == Sweep::Kind::kHoles) {
    record.holes_timed_out = false;
    ++record.residual_hole_passes;
    record.hole_time_this_round_s = 0.0;
    s.phase = SemanticPhase::kHoleCoverage;
    s.last_reason = "hole coverage again (" + std::to_string(record.residual_hole_passes) + " of " +
                    std::to_string(params_.max_residual_hole_passes) + "): " + std::to_string(s.holes) +
                    " holes left when T_hc ran out";
    return s.last_reason;
  }
  record.sweeping = true;
  const bool final = kind == Sweep::Kind::kFinal;
  record.final_swept = record.final_swept || final;
  ++s.sweeps;
  s.phase = SemanticPhase::kInspection;
  s.inspection_passes = 0;
  record.share_before_tour = s.inspected_share;
  record.share_at_sweep_start = s.inspected_share;
  const std::string below =
      ": " + percent(s.inspected_share) + " inspected, below the target " + percent(params_.inspected_share_complete);
  const std::uint32_t residual_sweeps = s.sweeps - (record.final_swept && !final ? 1 : 0);
  if (final)
    s.last_reason = "final sweep: " + percent(s.inspected_share) + " inspected";
  else if (residual_sweeps <= params_.max_residual_sweeps)
    s.last_reason =
        "residual sweep " + std::to_string(s.sweeps) + " of " + std::to_string(params_.max_residual_sweeps) + below;
  else
    s.last_reason = "further residual sweep " + std::to_string(residual_sweeps) + below +
                    ", its last sweep gained and more than " + percent(params_.sweep_on_while_budget_left) +
                    " of the budget is left";
  return s.last_reason;
}

void SemanticScheduler::endPhase(SemanticRecord& record, SemanticPhase phase, const std::string& reason) const {
  record.status.phase = phase;
  record.status.last_reason = reason;
  record.faces_when_finished = record.status.faces;
  record.sweeping = false;
  settle(record);
}

std::optional<SemanticScheduler::RoundEnd> SemanticScheduler::afterTour(MissionState& m, SemanticId id,
                                                                        bool holes_waiting, double spare_s) const {
  SemanticRecord& record = m.semantics.at(id);
  SemanticStatus& s = record.status;
  const double gain = s.inspected_share - record.share_before_tour;
  record.share_before_tour = s.inspected_share;
  ++s.inspection_passes;
  ++s.tours;
  // A tour that ends lower lost marks across a remesh (meshing carries them by geometry, so it
  // should not), or its mesh grew by more than the tour inspected.
  if (gain < -1e-3) ++s.negative_gain_tours;
  if (s.inspected_share < roundTarget(record) && s.inspection_passes < params_.max_inspection_passes &&
      gain >= params_.min_inspection_pass_gain && !holes_waiting) {  // Algorithm 2: new holes come first
    if (auto why = deferTours(m, id, spare_s)) {
      record.tours_later = true;
      return RoundEnd{SemanticPhase::kHolesDone, *why};
    }
    s.last_reason = "inspection tour " + std::to_string(s.inspection_passes) + " flown, another for the faces left";
    return std::nullopt;
  }
  std::string why = "inspection tour flown";
  if (s.inspection_passes > 1) why = std::to_string(s.inspection_passes) + " inspection tours flown";
  if (gain < params_.min_inspection_pass_gain && s.inspected_share < params_.inspected_share_complete)
    why += " (the last gained " + std::to_string(static_cast<int>(std::lround(100 * gain))) + " %)";
  return RoundEnd{SemanticPhase::kInspected, why};
}

std::optional<std::string> SemanticScheduler::reopenIfGrown(SemanticRecord& record) const {
  SemanticStatus& s = record.status;
  const bool finished = s.phase == SemanticPhase::kHolesDone || s.phase == SemanticPhase::kInspected;
  const double reopen_at = static_cast<double>(record.faces_when_finished) * (1.0 + params_.reopen_face_growth);
  if (params_.reopen_face_growth <= 0.0 || !finished || record.faces_when_finished == 0 ||
      static_cast<double>(s.faces) < reopen_at)
    return std::nullopt;
  s.last_reason = "reopened: mesh grew from " + std::to_string(record.faces_when_finished) + " to " +
                  std::to_string(s.faces) + " faces";
  s.phase = SemanticPhase::kDetected;
  ++s.reopen_count;
  record.hole_time_this_round_s = 0.0;
  return s.last_reason;
}

std::string SemanticScheduler::describeSightings(const MissionState& m, const std::vector<SemanticId>& ids) {
  std::string out;
  for (const SemanticId id : ids)
    out +=
        (out.empty() ? "" : ", ") + std::to_string(id) + " (" + std::to_string(m.sightings.at(id).points) + " points)";
  return out;
}

}  // namespace swap::supervisor
