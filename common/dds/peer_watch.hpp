#pragma once
// Whether a service's DDS data flows both ways with every other swap service, judged from the
// heartbeats alone: every service beats on swap/health twice a second and lists the services
// it hears. Fast DDS 2.9.1's secure discovery has a data race (eProsima/Fast-DDS#4188, fixed in
// later releases) that can leave a pair of participants matched, or authenticated, with no
// data between them for good. A participant caught in it cannot repair the pair; a new one
// (new GUID, new handshakes) can. Service restarts its participant when broken() says so.
//
// Each rule asks for something that never happened, so a peer that hangs or stops later (its
// heartbeat withheld for overdue work, SIGSTOP) is not taken for the race:
//  - heartbeat writers matched `grace` ago, none of which ever delivered a sample (the topic
//    keeps the last beat for late joiners, so a live service delivers one on match);
//  - a peer that lists the services it hears, never this one, for `grace`;
//  - a service that peers list, never heard here, for `grace`.
// Pure logic over wall seconds, not thread-safe: the owner locks.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace swap::dds {

class PeerWatch {
 public:
  struct Options {
    double grace_s = 15.0;  ///< how long a pair may stay silent before it counts as broken
    double alive_s = 2.0;   ///< a peer whose last beat is older is not listed as heard
  };
  struct Broken {
    std::string why;
    double silent_s = 0.0;  ///< since the silence began (or this service started beating)
  };

  PeerWatch(std::string self, Options options);

  /// This service beats from `now` on: nothing counts as silent before.
  void start(double now);
  /// A heartbeat writer (a unique key, e.g. its GUID) matched or unmatched this service's reader.
  void writerMatched(const std::string& writer, const std::string& who, double now);
  void writerUnmatched(const std::string& writer);
  /// A heartbeat of `service`, from `writer`, listing the services it hears.
  void heartbeat(const std::string& writer, const std::string& service, const std::vector<std::string>& heard,
                 double now);

  /// The services heard within alive_s, sorted (this service's own heartbeat lists them).
  std::vector<std::string> heard(double now) const;
  /// The first rule broken, or nullopt.
  std::optional<Broken> broken(double now) const;
  /// Started, at least one peer heard, and no pair silent (not even within the grace).
  bool whole(double now) const;

 private:
  struct Writer {
    std::string who;
    double matched_s = 0.0;
    bool delivered = false;
  };
  struct Peer {
    double first_s = 0.0, last_s = 0.0;
    std::vector<std::string> heard;
    bool listed_me = false;  ///< ever listed this service
  };
  bool alive(const Peer& p, double now) const { return now - p.last_s <= options_.alive_s; }
  double since(double t) const { return t > start_s_ ? t : start_s_; }
  /// The silent pairs: why and since when (unfiltered by the grace).
  std::vector<std::pair<std::string, double>> silences(double now) const;

  std::string self_;
  Options options_;
  bool started_ = false;
  double start_s_ = 0.0;
  std::map<std::string, Writer> writers_;
  std::map<std::string, Peer> peers_;
  std::map<std::string, double> listed_unheard_;  ///< services peers list, never heard here: since
};

}  // namespace swap::dds
