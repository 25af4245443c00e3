#pragma once
// The supervisor's side of planning: the one request outstanding, the one path being flown, and
// the failures in a row with the delay before the next try. The state machine decides what to
// ask for; this keeps what was asked, what came back, and what went wrong.

#include <cstdint>
#include <optional>
#include <string>

#include "supervisor/mission_types.hpp"

namespace swap::supervisor {
/// The budgets a plan request carries.
struct Budgets {
  double behaviour_time_left_s = 0.0;
  double mission_time_left_s = 0.0;
  std::uint32_t effort = 0;
};
}  // namespace swap::supervisor

namespace swap::supervisor {

class PlanExchange {
 public:
  explicit PlanExchange(const Params& params) : params_(params) {}

  struct Request {
    std::uint64_t id = 0;
    Behaviour behaviour = Behaviour::kExploration;
    SemanticId semantic = 0;
    double sent_at_s = 0.0;
  };
  struct Path {
    std::uint64_t id = 0;
    Behaviour behaviour = Behaviour::kExploration;
    SemanticId semantic = 0;
    double deadline_s = 0.0;
    bool retrace = false;  ///< the planner-free way home
  };

  // --- the request
  void sent(const Request& request) { outstanding_ = request; }
  const std::optional<Request>& outstanding() const { return outstanding_; }
  /// The outstanding request if `id` is its id (it is then no longer outstanding).
  std::optional<Request> answer(std::uint64_t id);
  /// The outstanding request if it has waited `timeout_s` at `now_s` (then no longer outstanding).
  std::optional<Request> expired(double now_s, double timeout_s);

  // --- the path
  void flying(const Path& path) { path_ = path; }
  const std::optional<Path>& path() const { return path_; }
  /// The active path if `id` is its id (it is then no longer active).
  std::optional<Path> ended(std::uint64_t id);
  /// The active path if its deadline has passed at `now_s` (then no longer active).
  std::optional<Path> overdue(double now_s);
  /// Drops the active path; true when there was one.
  bool abandon();

  // --- failures
  /// One more failure in a row: `reason` is the last; no new request before now + retry delay.
  void fail(double now_s, const std::string& reason, double retry_delay_s);
  /// A path arrived: the failures in a row are forgiven.
  void succeeded();
  /// A new behaviour starts with a clean slate.
  void restart();
  /// Another failure of the planner-free way home; their count.
  std::uint32_t failFallback(double now_s, double retry_delay_s);
  void resetFallback() { fallback_failures_ = 0; }
  std::uint32_t failures() const { return consecutive_failures_; }
  std::uint32_t fallbackFailures() const { return fallback_failures_; }
  const std::string& lastFailure() const { return last_failure_; }
  bool mayRequest(double now_s) const { return now_s >= retry_not_before_s_; }
  void waitBeforeRetry(double now_s, double delay_s) { retry_not_before_s_ = now_s + delay_s; }

  // --- map not ready: expected right after start, a failure only when it lasts
  /// How long the planner has reported the map not ready, counting from the first such answer.
  double mapNotReadyFor(double now_s);
  void mapReady() { map_not_ready_since_s_.reset(); }
  /// Starts the map-not-ready period anew at `now_s` (after it was counted as a failure).
  void mapNotReadyCounted(double now_s) { map_not_ready_since_s_ = now_s; }

  /// Nothing in flight (a restored mission): the next request may go at `now_s`.
  void clear(double now_s);

  // --- the rules: what a request asks, what an answer or a path's end comes to

  /// The request for `behaviour` (and `semantic`), given the next id; it is then outstanding.
  PlanRequest request(double now_s, std::uint64_t id, Behaviour behaviour, SemanticId semantic, const Budgets& budgets);
  /// What an answer to the outstanding request comes to.
  struct Verdict {
    enum class Kind : std::uint8_t {
      kFly,          ///< a path to fly (now active): send it
      kNoGain,       ///< nothing left for the behaviour
      kUnreachable,  ///< goals exist but none is reachable (no_path)
      kFailed,       ///< a failure, counted (`event` says which)
      kRetry,        ///< not a failure yet: ask again after the retry delay (map not ready)
    };
    Kind kind = Kind::kFailed;
    std::string event;  ///< for the status; empty for kFly and kNoGain
  };
  /// Judges a result of `request` (answer() returned it) that still serves the current behaviour;
  /// `what` names it in events ("exploration plan no_path: ...").
  Verdict judge(double now_s, const Request& request, const PlanResult& result, const std::string& what,
                Counters& counters);
  /// Counts a failure of the current behaviour: the event text.
  std::string failure(double now_s, const std::string& reason, Counters& counters);

 private:
  std::optional<Request> outstanding_;
  std::optional<Path> path_;
  std::uint32_t consecutive_failures_ = 0;
  std::uint32_t fallback_failures_ = 0;
  double retry_not_before_s_ = -1e300;
  std::optional<double> map_not_ready_since_s_;
  std::string last_failure_;  // the latest failed plan, for the reason a behaviour gives up
  Params params_;             // a copy: the machine that holds this may be copied
};

}  // namespace swap::supervisor
