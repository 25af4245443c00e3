#pragma once
// The one liveness table of the services the mission depends on (planner, mapping, vehicle).
// The node tells it when each service's heartbeat last arrived (wall time, as the heartbeats'
// lease is); the table decides who is alive, and remembers since when (mission time) a service
// has been lost, for the hold timeout.

#include <array>
#include <optional>
#include <vector>

#include "supervisor/mission_types.hpp"

namespace swap::supervisor {

class ServiceWatch {
 public:
  /// A liveness change found by refresh().
  struct Change {
    Service service;
    Liveness liveness;
    bool first = false;  ///< alive for the first time ("seen", not "back")
  };

  /// A heartbeat of `service` arrived at `wall_s` (any steady clock, in seconds).
  void beat(Service service, double wall_s);
  /// `service` said it is stopping: lost at the next refresh, whatever its last beat.
  void stopping(Service service);
  /// Who is alive now (a beat within `timeout_s` of `wall_s`): the changes since the last call.
  std::vector<Change> refresh(double wall_s, double timeout_s) const;

  /// Records a change (from refresh) at mission time `now_s`; false when it changes nothing.
  bool apply(const Change& change, double now_s);
  /// Every service counted lost from `now_s` until its next heartbeat (a restored mission).
  void loseAll(double now_s);

  bool lost(Service service) const { return at(service).lost; }
  bool anyLost() const;
  /// A service lost for at least `timeout_s` at `now_s`, if any (the first by enum order).
  std::optional<Service> lostLongerThan(double now_s, double timeout_s) const;
  std::array<bool, kServiceCount> alive() const;

 private:
  struct Health {
    std::optional<double> last_beat_s;  // wall clock
    bool seen_alive = false;
    bool lost = true;
    double lost_since_s = 0.0;  // mission clock
  };
  const Health& at(Service s) const { return health_[static_cast<std::size_t>(s)]; }
  std::array<Health, kServiceCount> health_{};
};

}  // namespace swap::supervisor
