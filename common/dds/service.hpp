#pragma once
// The skeleton every swap process runs in: command-line basics, logging, config, a DDS
// participant, the mission clock, SIGINT/SIGTERM handling, systemd notification
// (READY / WATCHDOG / STATUS) and a heartbeat on `swap/health` with a liveliness lease.
//
//   int main(int argc, char** argv) { return swap::dds::runService<MappingNode>("swap_mapping", argc, argv); }
//
// A Node is constructed from (Service&, const core::Config&) - it reads and validates its
// parameters there, so a bad config ends the process with exit code 2 before anything runs -
// and overrides `step()`, called every `period()`; its destructor stops its own threads.

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/clock.hpp"
#include "core/config.hpp"
#include "dds/participant.hpp"

namespace swap::dds {

/// A service's own command-line option: it sets one config key, as if the file said so
/// (`--duration 60` sets `duration_s`), so the key's type and range checks apply to it too.
struct ConfigOption {
  std::string flag;      ///< "--duration"
  std::string key;       ///< "duration_s"
  std::string help;
  bool is_flag = false;  ///< takes no value and sets the key to true
  char list_separator = 0;  ///< the value is a list of this separator's items (`-90:30`)
};

/// What a service's command line said: the options every service has and the config overrides.
struct ServiceArgs {
  std::optional<std::filesystem::path> config;  ///< --config FILE
  std::optional<int> domain;                    ///< --domain N (else $SWAP_DOMAIN_ID)
  std::string clock = "wall";                   ///< --clock wall|sim (else $SWAP_CLOCK)
  std::string log_level = "info";               ///< --log-level trace|debug|info|warn|error
  struct Override {
    std::string flag, key, value;
    char list_separator = 0;
  };
  std::vector<Override> overrides;              ///< from the service's ConfigOptions, in order
};

/// The command line of a service: its description and its own options.
struct ServiceCommandLine {
  std::string description;
  std::vector<ConfigOption> options;
};

/// Parses a service's command line (CLI11). Returns nullopt when it printed what was asked
/// (--help) or an error; `exit_code` is then 0 or 2.
std::optional<ServiceArgs> parseServiceArgs(const std::string& name, int argc, char** argv,
                                            const ServiceCommandLine& command_line, int& exit_code);

class Service {
 public:
  Service(std::string name, const ServiceArgs& args);
  ~Service();

  const std::string& name() const { return name_; }
  Participant& participant() { return *participant_; }
  /// Mission time: wall clock, or the simulator's clock with --clock sim.
  core::Clock& clock() { return *clock_; }
  bool simulatedClock() const { return simulated_; }
  const ServiceArgs& args() const { return args_; }

  /// One-line state for systemd (STATUS=) and the heartbeat.
  void setStatus(const std::string& status);
  /// Marks the service degraded (or healthy again) in its heartbeat.
  void setDegraded(bool degraded);
  /// The service has finished its work on a sensor sample stamped `stamp_ns`: its lag behind the
  /// sensor (clock now - stamp) goes into the heartbeat's mean and maximum. Thread-safe.
  void recordSensorLag(uint64_t stamp_ns);
  /// A worker thread's pledge that the work it starts now ends within `limit` (wall time). While
  /// any pledge is overdue the service withholds its heartbeat and its systemd watchdog pings, so
  /// a hung worker looks like what it is, a dead service: the supervisor holds, systemd restarts
  /// it. The pledge lasts as long as the returned object.
  class WorkPledge {
   public:
    WorkPledge(WorkPledge&& other) noexcept : service_(other.service_), id_(other.id_) { other.service_ = nullptr; }
    WorkPledge(const WorkPledge&) = delete;
    WorkPledge& operator=(const WorkPledge&) = delete;
    WorkPledge& operator=(WorkPledge&&) = delete;
    ~WorkPledge();

   private:
    friend class Service;
    WorkPledge(Service* service, uint64_t id) : service_(service), id_(id) {}
    Service* service_;
    uint64_t id_;
  };
  [[nodiscard]] WorkPledge pledge(std::string what, std::chrono::milliseconds limit);
  /// The first overdue pledge ("" if none): what it was and how late.
  std::string overdueWork() const;

  /// Sends READY=1 and starts heartbeats.
  void ready();
  /// Calls `step` every `period` of wall time until a stop is requested; keeps the watchdog fed.
  void spin(std::chrono::milliseconds period, const std::function<void()>& step);
  /// Ends spin(); the process then exits with `exit_code` (the first request wins).
  void requestStop(int exit_code = 0);
  bool stopping() const { return stop_.load(); }
  int exitCode() const { return exit_code_.load(); }
  /// The stop is a self-heal: the process starts over at once with a new participant, so the
  /// node keeps what it would keep over a crash (a checkpoint) rather than ending its run.
  bool restarting() const;

 private:
  struct Impl;
  void beat();
  void watchPeers();  // DDS-Security: the other services' heartbeats (dds/peer_watch.hpp)
  void checkPeers();  // a pair silent past its grace: stop with kExitSelfHeal

  std::string name_;
  ServiceArgs args_;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<core::Clock> clock_;
  bool simulated_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<int> exit_code_{0};
  std::unique_ptr<Impl> impl_;
};

/// Blocks SIGINT/SIGTERM in every thread and turns them into Service::requestStop() from one
/// dedicated thread. Call before any thread is started (runService does).
class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  void attach(Service* service);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Exit codes of a service process. kExitSelfHeal never leaves it: runService re-executes the
/// program (same pid, arguments and environment) once the service has stopped.
enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitConfig = 2, kExitSelfHeal = 75 };

/// What a service does, around the skeleton. Parameters are read in the constructor.
class Node {
 public:
  virtual ~Node() = default;
  /// Called every period() of wall time on the main thread.
  virtual void step() {}
  virtual std::chrono::milliseconds period() const { return std::chrono::milliseconds(100); }
};

using NodeFactory = std::function<std::unique_ptr<Node>(Service&, const core::Config&)>;

/// Runs a service's whole life: arguments, logging, config, participant, the node, the loop,
/// a clean stop on SIGINT/SIGTERM. Returns the process exit code (2 for a config error). A
/// self-heal (DDS-Security: a pair of participants left silent) re-executes the program.
int runService(const std::string& name, int argc, char** argv, const ServiceCommandLine& command_line,
               const NodeFactory& make_node);

/// Convenience for a Node type constructible from (Service&, const core::Config&).
template <class NodeType>
int runService(const std::string& name, int argc, char** argv, const ServiceCommandLine& command_line) {
  return runService(name, argc, argv, command_line,
                    [](Service& service, const core::Config& config) -> std::unique_ptr<Node> {
                      return std::make_unique<NodeType>(service, config);
                    });
}

}  // namespace swap::dds
