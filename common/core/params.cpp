#include "core/params.hpp"

#include <cmath>
#include <sstream>

namespace swap::core {

namespace {
std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

ParamCheck& ParamCheck::range(const char* key, double v, Range r) {
  if (!key_.empty()) return *this;
  if (!std::isfinite(v)) return rule(key, false, "must be finite (got " + number(v) + ")");
  return rule(key, v >= r.min && v <= r.max, "must be in [" + number(r.min) + ", " + number(r.max) + "] (got " + number(v) + ")");
}

ParamCheck& ParamCheck::above(const char* key, double v, double min, double max) {
  if (!key_.empty()) return *this;
  if (!std::isfinite(v)) return rule(key, false, "must be finite (got " + number(v) + ")");
  return rule(key, v > min && v <= max, "must be in (" + number(min) + ", " + number(max) + "] (got " + number(v) + ")");
}

ParamCheck& ParamCheck::rule(const char* key, bool ok, const std::string& problem) {
  if (key_.empty() && !ok) {
    key_ = key;
    problem_ = problem;
  }
  return *this;
}

void ParamCheck::done() const {
  if (!key_.empty()) throw ParamError(key_, problem_);
}

}  // namespace swap::core
