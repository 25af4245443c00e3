#include "dds/peer_watch.hpp"

#include <algorithm>
#include <cstdio>

namespace swap::dds {

PeerWatch::PeerWatch(std::string self, Options options) : self_(std::move(self)), options_(options) {}

void PeerWatch::start(double now) {
  started_ = true;
  start_s_ = now;
}

void PeerWatch::writerMatched(const std::string& writer, const std::string& who, double now) {
  auto [it, added] = writers_.try_emplace(writer);
  if (added) it->second = Writer{who, now, false};
}

void PeerWatch::writerUnmatched(const std::string& writer) { writers_.erase(writer); }

void PeerWatch::heartbeat(const std::string& writer, const std::string& service, const std::vector<std::string>& heard,
                          double now) {
  if (auto w = writers_.find(writer); w != writers_.end()) w->second.delivered = true;
  if (service == self_) return;  // another instance of this service (two ground stations): no peer
  auto [it, added] = peers_.try_emplace(service);
  Peer& p = it->second;
  if (added) p.first_s = now;
  p.last_s = now;
  p.heard = heard;
  listed_unheard_.erase(service);
  for (const auto& s : heard) {
    if (s == self_)
      p.listed_me = true;
    else if (!peers_.count(s))
      listed_unheard_.try_emplace(s, now);
  }
}

std::vector<std::string> PeerWatch::heard(double now) const {
  std::vector<std::string> out;
  for (const auto& [name, p] : peers_)
    if (alive(p, now)) out.push_back(name);
  return out;  // std::map: sorted
}

std::vector<std::pair<std::string, double>> PeerWatch::silences(double now) const {
  std::vector<std::pair<std::string, double>> out;
  if (!started_) return out;
  // Hears nobody: heartbeat writers matched, none ever delivered. (One silent writer among
  // others that deliver is left to the rules below: a real service is listed, or lists, and an
  // authorised participant that matches a writer and never writes must not restart everyone.)
  const bool any_delivered =
      std::any_of(writers_.begin(), writers_.end(), [](const auto& kv) { return kv.second.delivered; });
  if (!any_delivered && !writers_.empty()) {
    const auto first = std::min_element(writers_.begin(), writers_.end(), [](const auto& a, const auto& b) {
      return a.second.matched_s < b.second.matched_s;
    });
    out.emplace_back("hears no service though " + std::to_string(writers_.size()) +
                         " heartbeat writer(s) matched, the first of " + first->second.who,
                     since(first->second.matched_s));
  }
  for (const auto& [name, p] : peers_) {
    if (!alive(p, now) || p.listed_me || p.heard.empty()) continue;
    std::string list;
    for (const auto& s : p.heard) list += (list.empty() ? "" : ", ") + s;
    out.emplace_back(name + " hears " + list + " but never this service", since(p.first_s));
  }
  for (const auto& [name, t] : listed_unheard_) {
    // Only while a live peer still lists it: a service that stopped is no silence.
    const auto listing = std::find_if(peers_.begin(), peers_.end(), [&](const auto& kv) {
      return alive(kv.second, now) && std::count(kv.second.heard.begin(), kv.second.heard.end(), name);
    });
    if (listing != peers_.end())
      out.emplace_back(name + " is heard by " + listing->first + " but never here", since(t));
  }
  return out;
}

std::optional<PeerWatch::Broken> PeerWatch::broken(double now) const {
  for (const auto& [why, t] : silences(now)) {
    if (now - t < options_.grace_s) continue;
    char silent[32];
    std::snprintf(silent, sizeof(silent), " (silent %.1f s)", now - t);
    return Broken{why + silent, now - t};
  }
  return std::nullopt;
}

bool PeerWatch::whole(double now) const { return started_ && !heard(now).empty() && silences(now).empty(); }

}  // namespace swap::dds
