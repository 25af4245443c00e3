#pragma once
// The mission's time: how much is left, how long the way home takes, and how much of the rest
// a behaviour or a sweep may use. The return-home trigger and every "is there time for it"
// decision read it here.

#include <optional>
#include <string>
#include <utility>

#include "supervisor/mission_state.hpp"

namespace swap::supervisor {

class MissionBudget {
 public:
  explicit MissionBudget(const Params& params) : params_(params) {}

  void robotAt(const Vec3& position) { robot_ = position; }
  const std::optional<Vec3>& robot() const { return robot_; }
  /// The robot's position, or `home` before the first one is known.
  Vec3 where(const Vec3& home) const { return robot_.value_or(home); }
  /// The planner side's estimate of the way home [s], valid for time_to_home_max_age_s.
  void plannerTimeToHome(double value_s, double now_s) { planner_time_to_home_ = std::make_pair(value_s, now_s); }

  /// Mission time left at `now_s` (the whole budget before the start).
  double missionTimeLeft(const MissionState& m, double now_s) const;
  /// Time to fly home: the straight line at homing speed, or the planner's fresher, longer estimate.
  double timeToHome(const MissionState& m, double now_s) const;
  /// What is left beyond the way home and its reserve.
  double spare(const MissionState& m, double now_s) const;
  /// T_e or T_hc left; inspection and return home have no budget of their own and report the
  /// mission's margin.
  double behaviourTimeLeft(const MissionState& m, double now_s) const;
  /// Why the mission must go home now to make it within the budget (time left <= way home +
  /// reserve), if it must.
  std::optional<std::string> returnHomeDue(const MissionState& m, double now_s) const;
  /// Charges `dt_s` of mission time to what `mode` is doing: the behaviour timers run only while
  /// the behaviour is executed (not paused, not in hold).
  static void charge(MissionState& m, Mode mode, double dt_s);

 private:
  Params params_;  // a copy: the machine that holds this may be copied
  std::optional<Vec3> robot_;
  std::optional<std::pair<double, double>> planner_time_to_home_;  // (value, received at)
};

/// The node's estimate of the way home, which it reports to the machine (onTimeToHomeEstimate):
/// the retrace route at homing speed, or the planner's own estimate while that holds, which is
/// along the path it planned (while it is flown, with slack) and otherwise briefly.
class HomeEstimate {
 public:
  static constexpr double kMinValidityS = 30.0;       ///< [s] a planner estimate holds at least this long
  static constexpr double kPathValidityFactor = 2.0;  ///< ... and twice the cost of the path it came with

  /// The planner's estimate `time_to_home_s` came at `now_s` with a path of `path_cost_s` (0: none).
  void planned(double now_s, double time_to_home_s, double path_cost_s);
  /// The estimate at `now_s` given the retrace route's length.
  double estimate(double now_s, double retrace_length_m, double homing_speed_mps) const;

 private:
  std::optional<std::pair<double, double>> planner_;  // (valid until, seconds home)
};

}  // namespace swap::supervisor
