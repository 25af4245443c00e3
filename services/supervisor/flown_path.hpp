#pragma once
// The path the robot has flown, for the status and for the way home without a planner: poses
// kept every `spacing` metres, and beside them the same with its loops cut out (where the robot
// came back within `spacing` of an earlier point, both points were free), which reversed is the
// retrace route home.

#include <vector>

#include "supervisor/mission_types.hpp"

namespace swap::supervisor {

struct FlownPose {
  double x = 0, y = 0, z = 0;
  double yaw = 0;           ///< [rad] heading
  double camera_pitch = 0;  ///< [rad]
};

class FlownPath {
 public:
  static constexpr double kSpacingM = 0.5;

  /// Adds the robot's pose if it is at least kSpacingM from the last one kept; true if kept.
  bool add(const FlownPose& pose);
  /// The decimated trajectory, oldest first.
  const std::vector<FlownPose>& flown() const { return flown_; }
  /// The way home along known free space: the loop-free trajectory, newest first.
  std::vector<FlownPose> retraceHome() const { return {retrace_.rbegin(), retrace_.rend()}; }
  /// Length of the retrace route [m].
  double retraceLength() const;
  const std::vector<FlownPose>& loopFree() const { return retrace_; }
  /// Takes up a saved path (a restored mission).
  void assign(std::vector<FlownPose> flown, std::vector<FlownPose> loop_free);

 private:
  std::vector<FlownPose> flown_;
  std::vector<FlownPose> retrace_;
};

}  // namespace swap::supervisor
