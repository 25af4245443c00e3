#include "supervisor/service_watch.hpp"

#include <algorithm>

namespace swap::supervisor {

void ServiceWatch::beat(Service service, double wall_s) {
  health_[static_cast<std::size_t>(service)].last_beat_s = wall_s;
}

void ServiceWatch::stopping(Service service) { health_[static_cast<std::size_t>(service)].last_beat_s.reset(); }

std::vector<ServiceWatch::Change> ServiceWatch::refresh(double wall_s, double timeout_s) const {
  std::vector<Change> changes;
  for (std::size_t i = 0; i < kServiceCount; ++i) {
    const Health& h = health_[i];
    const bool alive = h.last_beat_s && wall_s - *h.last_beat_s < timeout_s;
    if (alive == !h.lost) continue;
    changes.push_back({static_cast<Service>(i), alive ? Liveness::kAlive : Liveness::kLost, alive && !h.seen_alive});
  }
  return changes;
}

bool ServiceWatch::apply(const Change& change, double now_s) {
  Health& h = health_[static_cast<std::size_t>(change.service)];
  if (change.liveness == Liveness::kAlive) {
    h.seen_alive = true;
    if (!h.lost) return false;
    h.lost = false;
    return true;
  }
  if (h.lost) return false;
  h.lost = true;
  h.lost_since_s = now_s;
  return true;
}

void ServiceWatch::loseAll(double now_s) {
  for (auto& h : health_) {
    h.seen_alive = true;
    h.lost = true;
    h.lost_since_s = now_s;
  }
}

bool ServiceWatch::anyLost() const {
  return std::any_of(health_.begin(), health_.end(), [](const Health& h) { return h.lost; });
}

std::optional<Service> ServiceWatch::lostLongerThan(double now_s, double timeout_s) const {
  for (std::size_t i = 0; i < kServiceCount; ++i)
    if (health_[i].lost && now_s - health_[i].lost_since_s >= timeout_s) return static_cast<Service>(i);
  return std::nullopt;
}

std::array<bool, kServiceCount> ServiceWatch::alive() const {
  std::array<bool, kServiceCount> out{};
  for (std::size_t i = 0; i < kServiceCount; ++i) out[i] = !health_[i].lost;
  return out;
}

}  // namespace swap::supervisor
