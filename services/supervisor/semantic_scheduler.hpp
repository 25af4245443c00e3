#pragma once
// Which semantic the mission serves next, and why (SWAP's Algorithms 1 and 2 and the rounds that
// use the time left): hole coverage before inspection, the closest first, deferred semantics
// last; at the end, hole rounds again, residual sweeps and the final sweep while time allows.
// Pure queries over the mission's state; the state machine carries the choices out.

#include <optional>
#include <string>
#include <vector>

#include "supervisor/mission_state.hpp"

namespace swap::supervisor {

/// A round that uses the time left once nothing else is: its semantic and kind.
struct Sweep {
  enum class Kind : std::uint8_t {
    kHoles,     ///< hole coverage again: T_hc ran out with holes left
    kResidual,  ///< inspection of a semantic below target
    kFinal,     ///< the final inspection round over every semantic below 100 %
  };
  SemanticId id = 0;
  Kind kind = Kind::kResidual;
};

class SemanticScheduler {
 public:
  explicit SemanticScheduler(const Params& params) : params_(params) {}

  bool wantsHoleCoverage(const SemanticRecord& record) const;
  bool wantsInspection(const SemanticRecord& record) const;
  bool hasPendingWork(const MissionState& m) const;
  /// Semantics seen by mapping (min_sighted_points) without a mesh yet, not given up on.
  std::vector<SemanticId> awaitedMeshes(const MissionState& m) const;
  /// The closest semantic that wants hole coverage (or inspection), from `from`; deferred ones
  /// and those whose further tours wait come after all others, ties go to the lower id.
  std::optional<SemanticId> closest(const MissionState& m, const Vec3& from, bool for_hole_coverage) const;
  /// Time the mission has for the sweeps: to spare beyond the way home and its reserve, and left
  /// of its budget.
  struct SweepTime {
    double spare_s = 0.0;
    double left_s = 0.0;
  };
  /// The next sweep due with the time given (or regardless of time, to tell why none came).
  std::optional<Sweep> sweepCandidate(const MissionState& m, const Vec3& from, SweepTime time,
                                      bool ignore_time = false) const;
  /// Whether `record`'s semantic, below target, still has work its planner finds: its latest
  /// sweep raised its share and not all its open faces are judged unreachable.
  static bool sweepsStillGain(const SemanticRecord& record);
  /// The inspected share at which a semantic's current inspection round ends.
  double roundTarget(const SemanticRecord& record) const;
  /// Why another tour of `id` should wait for the other semantics' first tours, if it should.
  std::optional<std::string> deferTours(const MissionState& m, SemanticId id, double spare_s) const;
  /// "; below target: semantic 3 at 91.2 % after ..." for the end reason ("" when none is).
  std::string belowTargetSummary(const MissionState& m) const;
  /// A semantic that reached its target without a tour of its own counts as inspected.
  void settle(SemanticRecord& record) const;

  // Rounds: what starting or ending one does to its semantic's record.
  void beginHoleCoverage(SemanticRecord& record) const;
  void beginInspection(SemanticRecord& record) const;
  /// Starts `sweep` on its semantic's record; returns what it is, for the reasons.
  std::string beginSweep(SemanticRecord& record, Sweep::Kind kind) const;
  /// Ends the semantic's current phase in `phase`.
  void endPhase(SemanticRecord& record, SemanticPhase phase, const std::string& reason) const;
  /// How a round ends after a tour was flown: in `phase`, for `reason`.
  struct RoundEnd {
    SemanticPhase phase;
    std::string reason;
  };
  /// After a tour of `id`: nothing while another tour follows (its record says so), else how the
  /// round ends (the further tours may wait for the others' first: `tours_later`).
  std::optional<RoundEnd> afterTour(MissionState& m, SemanticId id, bool holes_waiting, double spare_s) const;
  /// Reopens a finished semantic whose mesh grew by reopen_face_growth; why, if it did.
  std::optional<std::string> reopenIfGrown(SemanticRecord& record) const;
  /// "3 (150 points), 5 (900 points)": semantics awaited for their meshes.
  static std::string describeSightings(const MissionState& m, const std::vector<SemanticId>& ids);

 private:
  Params params_;  // a copy: the machine that holds this may be copied
};

}  // namespace swap::supervisor
