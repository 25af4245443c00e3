#include "planner/point_to_point.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <mutex>

namespace swap::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

core::Vec3 toVec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

/// Straight motions checked by the swap collision checker (not OMPL's discretisation).
class SegmentValidator : public ob::MotionValidator {
 public:
  SegmentValidator(const ob::SpaceInformationPtr& si, const CollisionChecker& checker)
      : ob::MotionValidator(si), checker_(checker) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    ++checks_;
    return checker_.segmentFree(toVec(a), toVec(b));
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    ++checks_;
    const core::Vec3 pa = toVec(a), pb = toVec(b);
    const auto blocked = checker_.firstBlocked(pa, pb);
    if (!blocked) return true;
    last_valid.second = blocked->last_free;  // a checked sample, or the start
    if (last_valid.first) si_->getStateSpace()->interpolate(a, b, last_valid.second, last_valid.first);
    return false;
  }
  std::size_t checks() const { return checks_; }

 private:
  const CollisionChecker& checker_;
  mutable std::size_t checks_ = 0;  // RRT-Connect checks from one thread
};

}  // namespace

std::optional<std::vector<core::Vec3>> planPointToPoint(const CollisionChecker& checker, const core::Aabb& region,
                                                        const core::Vec3& start, const core::Vec3& goal,
                                                        const PointToPointParams& params) {
  if (!checker.pointFree(goal)) return std::nullopt;
  if (checker.segmentFree(start, goal)) return std::vector<core::Vec3>{start, goal};
  // OMPL seeds every planner's generator from one process-wide seed, which can be set only before
  // the first use (again, it logs an error each time and changes nothing): the first call's seed.
  static std::once_flag seeded;
  std::call_once(seeded, [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(params.seed));
  });
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, std::min({region.min[i], start[i], goal[i]}));
    bounds.setHigh(i, std::max({region.max[i], start[i], goal[i]}));
  }
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  // The start may be a blocked robot's pose (it backs away along the first edge, see segmentFree).
  setup.setStateValidityChecker([&checker](const ob::State* s) { return checker.startAllowed(toVec(s)); });
  const auto validator = std::make_shared<SegmentValidator>(setup.getSpaceInformation(), checker);
  setup.getSpaceInformation()->setMotionValidator(validator);
  auto planner = std::make_shared<og::RRTConnect>(setup.getSpaceInformation());
  planner->setRange(params.range);
  setup.setPlanner(planner);
  ob::ScopedState<> from(space), to(space);
  for (int i = 0; i < 3; ++i) {
    from[i] = start[i];
    to[i] = goal[i];
  }
  setup.setStartAndGoalStates(from, to);
  const auto done = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(params.time_budget_s),
      ob::PlannerTerminationCondition([&] { return validator->checks() >= params.max_motion_checks; }));
  if (setup.solve(done) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
  setup.simplifySolution(0.5 * params.time_budget_s);
  std::vector<core::Vec3> path;
  for (const auto* s : setup.getSolutionPath().getStates()) path.push_back(toVec(s));
  return path;
}

}  // namespace swap::planner
