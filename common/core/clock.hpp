#pragma once
// One clock abstraction for every service: the wall clock on a robot, the simulator's clock
// (`swap/sim/clock`) under simulation. Code never calls std::chrono::system_clock directly for
// mission time, so a test can inject a ManualClock and a simulation can run faster than real time.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace swap::core {

using TimeNs = uint64_t;  ///< [ns] on the swap clock

constexpr TimeNs secondsToNs(double s) { return static_cast<TimeNs>(s * 1e9); }
constexpr double nsToSeconds(TimeNs ns) { return static_cast<double>(ns) * 1e-9; }

/// Source of mission time.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time [ns].
  virtual TimeNs now() const = 0;
  /// Blocks until now() >= t or `wakeup()` is called; returns true if the time was reached.
  virtual bool sleepUntil(TimeNs t) = 0;
  /// Wakes every sleeper early (used on shutdown).
  virtual void wakeup() = 0;
  /// True once the clock has a meaningful time (a simulated clock waits for its first tick).
  virtual bool valid() const { return true; }
};

/// Wall time since the Unix epoch (steady for sleeping).
class WallClock final : public Clock {
 public:
  TimeNs now() const override;
  bool sleepUntil(TimeNs t) override;
  void wakeup() override;

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  uint64_t wake_generation_ = 0;
};

/// Time set from outside: by the `swap/sim/clock` subscriber, or by a test. Never goes back.
class ManualClock final : public Clock {
 public:
  TimeNs now() const override;
  bool sleepUntil(TimeNs t) override;
  void wakeup() override;
  bool valid() const override { return valid_.load(); }
  /// Advances to `t`; an older time is ignored (returns false).
  bool set(TimeNs t);
  void advance(TimeNs dt) { set(now() + dt); }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::atomic<TimeNs> now_{0};
  std::atomic<bool> valid_{false};
  uint64_t wake_generation_ = 0;
};

}  // namespace swap::core
