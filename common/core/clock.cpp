#include "core/clock.hpp"

namespace swap::core {

TimeNs WallClock::now() const {
  return static_cast<TimeNs>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

bool WallClock::sleepUntil(TimeNs t) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto generation = wake_generation_;
  while (wake_generation_ == generation) {
    const auto current = now();
    if (current >= t) return true;
    cv_.wait_for(lock, std::chrono::nanoseconds(t - current));
  }
  return now() >= t;
}

void WallClock::wakeup() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++wake_generation_;
  }
  cv_.notify_all();
}

TimeNs ManualClock::now() const { return now_.load(); }

bool ManualClock::set(TimeNs t) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (valid_ && t < now_.load()) return false;
    now_.store(t);
    valid_.store(true);
  }
  cv_.notify_all();
  return true;
}

bool ManualClock::sleepUntil(TimeNs t) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto generation = wake_generation_;
  cv_.wait(lock, [&] { return now_.load() >= t || wake_generation_ != generation; });
  return now_.load() >= t;
}

void ManualClock::wakeup() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++wake_generation_;
  }
  cv_.notify_all();
}

}  // namespace swap::core
