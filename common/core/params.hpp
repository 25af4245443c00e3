#pragma once
// Each parameter's range is declared once: in its struct's validate(), named by the parameter's
// config key. A struct read from a file (fromConfig reads the values, then validates) and one
// built in code (tests, tools) pass the same checks, and an error names the key a user edits.
//
//   void Params::validate() const {
//     core::ParamCheck()
//         .range("hold_timeout_s", hold_timeout_s, {0.1, 3600})
//         .rule("planning_time_budget_s", planning_time_budget_s < planner_timeout_s, "must be < planner_timeout_s")
//         .done();
//   }
//   ... fromConfig: core::validateConfig(config, [&] { p.validate(); }, "gain.");

#include <stdexcept>
#include <string>

#include "core/config.hpp"

namespace swap::core {

/// A parameter outside its range or breaking a rule; key() is its config key.
class ParamError : public std::invalid_argument {
 public:
  ParamError(std::string key, std::string problem)
      : std::invalid_argument(key + ": " + problem), key_(std::move(key)), problem_(std::move(problem)) {}
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string key_, problem_;
};

/// Collects the first violation of a struct's parameters; done() throws it.
class ParamCheck {
 public:
  /// `v` finite and within `r` (inclusive).
  ParamCheck& range(const char* key, double v, Range r);
  /// `v` finite, above `min` (exclusive) and at most `max`.
  ParamCheck& above(const char* key, double v, double min, double max = Range{}.max);
  /// A rule across parameters, reported under `key`.
  ParamCheck& rule(const char* key, bool ok, const std::string& problem);
  /// Throws ParamError for the first violation, if any.
  void done() const;

 private:
  std::string key_, problem_;
};

/// Runs `validate` (which throws ParamError) and reports its error as the config's, under
/// `prefix` + the key it names (exit code 2 for a service).
template <class Validate>
void validateConfig(const Config& config, Validate&& validate, const std::string& prefix = "") {
  try {
    validate();
  } catch (const ParamError& e) {
    config.fail(prefix + e.key(), e.problem());
  }
}

}  // namespace swap::core
