#include "planner/plan_types.hpp"

namespace swap::planner {

double PlannedPath::length() const {
  double l = 0;
  for (size_t i = 0; i + 1 < points.size(); ++i) l += (points[i + 1] - points[i]).norm();
  return l;
}

}  // namespace swap::planner
