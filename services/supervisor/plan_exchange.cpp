#include "supervisor/plan_exchange.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "supervisor/text.hpp"

namespace swap::supervisor {

std::optional<PlanExchange::Request> PlanExchange::answer(std::uint64_t id) {
  if (!outstanding_ || outstanding_->id != id) return std::nullopt;
  return std::exchange(outstanding_, std::nullopt);
}

std::optional<PlanExchange::Request> PlanExchange::expired(double now_s, double timeout_s) {
  if (!outstanding_ || now_s - outstanding_->sent_at_s < timeout_s) return std::nullopt;
  return std::exchange(outstanding_, std::nullopt);
}

std::optional<PlanExchange::Path> PlanExchange::ended(std::uint64_t id) {
  if (!path_ || path_->id != id) return std::nullopt;
  return std::exchange(path_, std::nullopt);
}

std::optional<PlanExchange::Path> PlanExchange::overdue(double now_s) {
  if (!path_ || now_s < path_->deadline_s) return std::nullopt;
  return std::exchange(path_, std::nullopt);
}

bool PlanExchange::abandon() { return std::exchange(path_, std::nullopt).has_value(); }

void PlanExchange::fail(double now_s, const std::string& reason, double retry_delay_s) {
  ++consecutive_failures_;
  last_failure_ = reason;
  retry_not_before_s_ = now_s + retry_delay_s;
}

void PlanExchange::succeeded() {
  consecutive_failures_ = 0;
  last_failure_.clear();
  map_not_ready_since_s_.reset();
}

void PlanExchange::restart() {
  consecutive_failures_ = 0;
  last_failure_.clear();
  retry_not_before_s_ = -1e300;
  map_not_ready_since_s_.reset();
}

std::uint32_t PlanExchange::failFallback(double now_s, double retry_delay_s) {
  retry_not_before_s_ = now_s + retry_delay_s;
  return ++fallback_failures_;
}

double PlanExchange::mapNotReadyFor(double now_s) {
  if (!map_not_ready_since_s_) map_not_ready_since_s_ = now_s;
  return now_s - *map_not_ready_since_s_;
}

void PlanExchange::clear(double now_s) {
  outstanding_.reset();
  path_.reset();
  consecutive_failures_ = 0;
  fallback_failures_ = 0;
  last_failure_.clear();
  map_not_ready_since_s_.reset();
  retry_not_before_s_ = now_s;
}

PlanRequest PlanExchange::request(double now_s, std::uint64_t id, Behaviour behaviour, SemanticId semantic,
                                  const Budgets& budgets) {
  PlanRequest r;
  r.request_id = id;
  r.behaviour = behaviour;
  r.semantic = semantic;
  r.planning_time_budget_s = params_.planning_time_budget_s;
  r.behaviour_time_left_s = budgets.behaviour_time_left_s;
  r.mission_time_left_s = std::max(0.0, budgets.mission_time_left_s);
  r.effort = budgets.effort;
  sent({id, behaviour, semantic, now_s});
  return r;
}

std::string PlanExchange::failure(double now_s, const std::string& reason, Counters& counters) {
  fail(now_s, reason, params_.plan_retry_delay_s);
  ++counters.plan_failures;
  return reason + " (failure " + std::to_string(consecutive_failures_) + " of " +
         std::to_string(params_.max_consecutive_failures) + ")";
}

PlanExchange::Verdict PlanExchange::judge(double now_s, const Request& request, const PlanResult& result,
                                          const std::string& what, Counters& counters) {
  using Kind = Verdict::Kind;
  switch (result.status) {
    case PlanStatus::kFound:
      if (!std::isfinite(result.path_cost_s) || result.path_cost_s < 0.0)
        return {Kind::kFailed, failure(now_s, "planner returned a path with an invalid cost", counters)};
      ++counters.plans_found;
      ++counters.paths_sent;
      counters.planned_path_cost_s += result.path_cost_s;
      mapReady();
      flying({request.id, request.behaviour, request.semantic,
              now_s + result.path_cost_s * params_.path_timeout_factor + params_.path_timeout_margin_s, false});
      return {Kind::kFly, ""};
    case PlanStatus::kNoGain:
      return {Kind::kNoGain, ""};
    case PlanStatus::kNoPath:
      // In hole coverage, no reachable viewpoint ends the semantic's round rather than counting.
      if (request.behaviour == Behaviour::kHoleCoverage) return {Kind::kUnreachable, what};
      return {Kind::kFailed, failure(now_s, what, counters)};
    case PlanStatus::kMapNotReady: {
      // Expected right after start: retried without counting until it lasts too long.
      const double lasted = mapNotReadyFor(now_s);
      if (lasted < params_.map_not_ready_timeout_s) {
        waitBeforeRetry(now_s, params_.plan_retry_delay_s);
        return {Kind::kRetry, what};
      }
      auto event = failure(now_s, "map not ready for " + seconds(lasted), counters);
      mapNotReadyCounted(now_s);
      return {Kind::kFailed, event};
    }
    case PlanStatus::kTimedOut:
    case PlanStatus::kInvalid:
      break;
  }
  return {Kind::kFailed, failure(now_s, what, counters)};
}

}  // namespace swap::supervisor
