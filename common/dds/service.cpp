#include "dds/service.hpp"

#include <signal.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/cli.hpp"
#include "core/log.hpp"
#include "dds/endpoints.hpp"
#include "dds/peer_watch.hpp"
#include "dds/rejections.hpp"
#include "swap_msgs/healthPubSubTypes.h"
#include "swap_msgs/simPubSubTypes.h"

namespace swap::dds {

namespace {

constexpr auto kHeartbeatPeriod = std::chrono::milliseconds(500);
/// Restarts for a silent pair so far and the wall time (ms since the epoch) the first silence
/// began, handed to the re-executed process: "N:MS".
constexpr const char* kSelfHealEnv = "SWAP_SELF_HEAL";
/// A silent pair's grace: 15 s, doubled after each restart up to 4 min, so that a pair no
/// restart repairs (a peer without this service's permissions, say) costs little.
double healGrace(unsigned heals) { return std::min(240.0, 15.0 * static_cast<double>(1u << std::min(heals, 8u))); }

/// What kSelfHealEnv says: restarts so far and when the first silence began ({0, 0}: none).
struct HealRecord {
  unsigned heals = 0;
  long long since_ms = 0;
};
HealRecord healRecord() {
  HealRecord r;
  const char* env = std::getenv(kSelfHealEnv);
  if (!env || std::sscanf(env, "%u:%lld", &r.heals, &r.since_ms) != 2) return {};
  return r;
}

int64_t epochMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string guidKey(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}

std::string hostName() {
  char buffer[256] = {};
  gethostname(buffer, sizeof(buffer) - 1);
  return buffer;
}

}  // namespace

std::optional<ServiceArgs> parseServiceArgs(const std::string& name, int argc, char** argv,
                                            const ServiceCommandLine& command_line, int& exit_code) {
  ServiceArgs args;
  CLI::App app(command_line.description, name);
  app.get_formatter()->column_width(34);
  std::string config;
  int domain = -1;
  std::string short_name = core::serviceShortName(name);
  for (auto& c : short_name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  app.add_option("--config", config, "config file (default: $SWAP_" + short_name + "_CONFIG, /etc/swap/, the data dir)");
  app.add_option("--domain", domain, "DDS domain (default: $SWAP_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  app.add_option("--clock", args.clock, "time source")
      ->envname("SWAP_CLOCK")
      ->check(CLI::IsMember({"wall", "sim"}))
      ->capture_default_str();
  app.add_option("--log-level", args.log_level, "log level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  std::vector<std::string> values(command_line.options.size());
  std::vector<CLI::Option*> given(command_line.options.size());
  for (size_t i = 0; i < command_line.options.size(); ++i) {
    const auto& o = command_line.options[i];
    const std::string help = o.help + " (config: " + o.key + ")";
    given[i] = o.is_flag ? app.add_flag(o.flag, help) : app.add_option(o.flag, values[i], help);
  }
  if (const auto code = core::parseCommandLine(app, argc, argv)) {
    exit_code = *code;
    return std::nullopt;
  }
  if (!config.empty()) args.config = config;
  if (domain >= 0) args.domain = domain;
  for (size_t i = 0; i < command_line.options.size(); ++i) {
    const auto& o = command_line.options[i];
    if (given[i]->count() > 0) args.overrides.push_back({o.flag, o.key, o.is_flag ? "true" : values[i], o.list_separator});
  }
  return args;
}

struct Service::Impl {
  std::unique_ptr<Writer<swap::msgs::health::HeartbeatPubSubType>> heartbeat;
  std::unique_ptr<Reader<swap::msgs::sim::ClockPubSubType>> sim_clock;
  std::mutex mutex;
  std::condition_variable wake;
  std::string status = "starting";
  swap::msgs::health::ServiceState state = swap::msgs::health::SERVICE_STARTING;
  bool degraded = false;
  uint64_t beat_seq = 0;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  uint64_t watchdog_usec = 0;
  std::chrono::steady_clock::time_point last_watchdog{};
  std::thread heartbeat_thread;  // beats on its own: a long step (or a wait) must not look like a death
  std::condition_variable heartbeat_wake;
  std::map<uint64_t, std::pair<std::string, std::chrono::steady_clock::time_point>> pledges;  // what, deadline
  uint64_t next_pledge = 1;
  bool withholding = false;  // heartbeats withheld for an overdue pledge (logged once per episode)
  double lag_sum_s = 0.0, lag_max_s = 0.0;  // recordSensorLag
  uint64_t lag_samples = 0;
  // Self-healing (DDS-Security only): the other services' heartbeats, and restarts so far.
  std::unique_ptr<Reader<swap::msgs::health::HeartbeatPubSubType>> peer_reader;
  std::mutex peer_mutex;
  std::unique_ptr<PeerWatch> peers;
  unsigned heals = 0;
  int64_t silent_since_ms = 0;  // when the first silence began (epoch ms), 0: never healed
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); }
};

Service::WorkPledge::~WorkPledge() {
  if (!service_) return;
  std::lock_guard<std::mutex> lock(service_->impl_->mutex);
  service_->impl_->pledges.erase(id_);
}

Service::WorkPledge Service::pledge(std::string what, std::chrono::milliseconds limit) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const uint64_t id = impl_->next_pledge++;
  impl_->pledges[id] = {std::move(what), std::chrono::steady_clock::now() + limit};
  return WorkPledge(this, id);
}

std::string Service::overdueWork() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto now = std::chrono::steady_clock::now();
  for (const auto& [id, p] : impl_->pledges)
    if (now > p.second)
      return p.first + " overdue by " + std::to_string(std::chrono::duration<double>(now - p.second).count()) + " s";
  return "";
}

Service::Service(std::string name, const ServiceArgs& args)
    : name_(std::move(name)), args_(args), impl_(std::make_unique<Impl>()) {
  ParticipantOptions options;
  options.name = name_;
  options.domain = args.domain;
  // After a self-heal, another participant id than the pid's: other shared-memory ports, in
  // case what silenced the old participant was its port (a segment it cannot open, say).
  if (const unsigned heals = healRecord().heals; heals > 0)
    options.participant_id = static_cast<int>((static_cast<unsigned>(getpid()) + 7 * heals) % kParticipantIds);
  participant_ = std::make_unique<Participant>(options);
  impl_->heartbeat = std::make_unique<Writer<swap::msgs::health::HeartbeatPubSubType>>(*participant_, topics::kHealth);
  if (participant_->secure()) watchPeers();
  if (args.clock == "sim") {
    auto manual = std::make_unique<core::ManualClock>();
    auto* raw = manual.get();
    clock_ = std::move(manual);
    simulated_ = true;
    impl_->sim_clock = std::make_unique<Reader<swap::msgs::sim::ClockPubSubType>>(
        *participant_, topics::kClock,
        [raw](const swap::msgs::sim::Clock& tick, const fdds::SampleInfo&) { raw->set(tick.time_ns()); });
  } else {
    clock_ = std::make_unique<core::WallClock>();
  }
  if (sd_watchdog_enabled(0, &impl_->watchdog_usec) <= 0) impl_->watchdog_usec = 0;
  spdlog::info("{} on DDS domain {}, {} clock", name_, participant_->domain(), args.clock);
}

void Service::watchPeers() {
  const HealRecord record = healRecord();
  impl_->heals = record.heals;
  impl_->silent_since_ms = record.since_ms;
  unsetenv(kSelfHealEnv);
  impl_->peers = std::make_unique<PeerWatch>(name_, PeerWatch::Options{healGrace(impl_->heals), 2.0});
  const auto own = participant_->get().guid().guidPrefix;
  try {
    impl_->peer_reader = std::make_unique<Reader<swap::msgs::health::HeartbeatPubSubType>>(
        *participant_, topics::kHealth,
        [this](const swap::msgs::health::Heartbeat& hb, const fdds::SampleInfo& info) {
          // Only a service's own identity speaks for it (as the supervisor checks): a heartbeat
          // in another's name must not make this one restart.
          if (!identityOfService(participant_->senderIdentity(info), hb.service())) return;
          std::lock_guard<std::mutex> lock(impl_->peer_mutex);
          impl_->peers->heartbeat(guidKey(info.sample_identity.writer_guid()), hb.service(), hb.heard(),
                                  impl_->seconds());
        },
        Reader<swap::msgs::health::HeartbeatPubSubType>::LivelinessCallback{},
        [this, own](const fdds::SubscriptionMatchedStatus& status) {
          const auto guid = eprosima::fastrtps::rtps::iHandle2GUID(status.last_publication_handle);
          if (guid.guidPrefix == own) return;  // this service's own writer
          std::lock_guard<std::mutex> lock(impl_->peer_mutex);
          if (status.current_count_change > 0)
            impl_->peers->writerMatched(guidKey(guid), participant_->identityOf(guid), impl_->seconds());
          else if (status.current_count_change < 0)
            impl_->peers->writerUnmatched(guidKey(guid));
        });
  } catch (const std::runtime_error& e) {
    // Permissions issued before the services read each other's heartbeats: run without healing.
    spdlog::warn("self-healing discovery off: {}; re-issue this identity (swap_pki.py issue {} --force)", e.what(),
                 defaultIdentity(name_));
    impl_->peers.reset();
  }
}

void Service::checkPeers() {
  if (!impl_->peers || stopping()) return;
  std::lock_guard<std::mutex> lock(impl_->peer_mutex);
  const double now = impl_->seconds();
  if (const auto broken = impl_->peers->broken(now)) {
    if (impl_->silent_since_ms == 0) impl_->silent_since_ms = epochMs() - static_cast<int64_t>(1e3 * broken->silent_s);
    ++impl_->heals;
    spdlog::error(
        "self-heal {}: {}: restarting with a new DDS participant (a pair left silent, as Fast DDS 2.9.1's "
        "secure discovery race leaves one)",
        impl_->heals, broken->why);
    const std::string env = std::to_string(impl_->heals) + ":" + std::to_string(impl_->silent_since_ms);
    setenv(kSelfHealEnv, env.c_str(), 1);
    requestStop(kExitSelfHeal);
  } else if (impl_->silent_since_ms != 0 && impl_->peers->whole(now)) {
    spdlog::info("self-heal {}: healed, every peer heard and hearing this service {:.1f} s after the silence began",
                 impl_->heals, 1e-3 * static_cast<double>(epochMs() - impl_->silent_since_ms));
    impl_->silent_since_ms = 0;
  }
}

Service::~Service() {
  requestStop(exitCode());
  impl_->heartbeat_wake.notify_all();
  if (impl_->heartbeat_thread.joinable()) impl_->heartbeat_thread.join();
  impl_->state = swap::msgs::health::SERVICE_STOPPING;
  beat();
  impl_->peer_reader.reset();
  impl_->sim_clock.reset();
  impl_->heartbeat.reset();
  participant_.reset();
}

void Service::setStatus(const std::string& status) {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->status == status) return;
    impl_->status = status;
  }
  sd_notifyf(0, "STATUS=%s", status.c_str());
}

void Service::setDegraded(bool degraded) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->degraded = degraded;
}

void Service::recordSensorLag(uint64_t stamp_ns) {
  if (!clock_->valid() || stamp_ns == 0) return;
  const double lag = 1e-9 * (static_cast<double>(clock_->now()) - static_cast<double>(stamp_ns));
  if (!std::isfinite(lag) || lag < 0.0) return;  // a stamp from the future (another clock) says nothing
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->lag_sum_s += lag;
  impl_->lag_max_s = std::max(impl_->lag_max_s, lag);
  ++impl_->lag_samples;
}

void Service::ready() {
  impl_->state = swap::msgs::health::SERVICE_READY;
  sd_notify(0, "READY=1");
  if (impl_->peers) {
    std::lock_guard<std::mutex> lock(impl_->peer_mutex);
    impl_->peers->start(impl_->seconds());
  }
  beat();
  impl_->heartbeat_thread = std::thread([this] {
    std::unique_lock<std::mutex> lock(impl_->mutex);
    while (!stopping()) {
      impl_->heartbeat_wake.wait_for(lock, kHeartbeatPeriod, [this] { return stopping(); });
      if (stopping()) break;
      lock.unlock();
      beat();
      checkPeers();
      lock.lock();
    }
  });
  spdlog::info("ready");
}

void Service::beat() {
  if (!stopping()) {
    const auto overdue = overdueWork();
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (!overdue.empty()) {
      if (!impl_->withholding) spdlog::error("heartbeat withheld: {}", overdue);
      impl_->withholding = true;
      return;
    }
    if (impl_->withholding) spdlog::info("heartbeat resumed: the overdue work ended");
    impl_->withholding = false;
  }
  swap::msgs::health::Heartbeat hb;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    hb.header().seq(++impl_->beat_seq);
    hb.status(impl_->status);
    hb.sensor_lag_mean(impl_->lag_samples ? impl_->lag_sum_s / static_cast<double>(impl_->lag_samples) : 0.0);
    hb.sensor_lag_max(impl_->lag_max_s);
    hb.lag_samples(impl_->lag_samples);
    hb.state(impl_->degraded && impl_->state == swap::msgs::health::SERVICE_READY ? swap::msgs::health::SERVICE_DEGRADED
                                                                            : impl_->state);
  }
  hb.header().stamp_ns(clock_->now());
  hb.header().frame_id("");
  hb.service(name_);
  hb.pid(static_cast<uint32_t>(getpid()));
  hb.host(hostName());
  hb.uptime(std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->started).count());
  hb.security(participant_->securityState());
  if (impl_->peers) {
    std::lock_guard<std::mutex> lock(impl_->peer_mutex);
    hb.heard(impl_->peers->heard(impl_->seconds()));
  }
  const auto& rejections = Rejections::process();
  hb.rejected(rejections.total());
  for (const auto& r : rejections.top(bounds::kRejections)) {
    msgs::health::Rejection out;
    out.topic(r.topic);
    out.sender(r.sender);
    out.count(r.count);
    out.last_reason(r.last_reason.substr(0, 512));
    hb.rejections().push_back(std::move(out));
  }
  if (impl_->heartbeat) impl_->heartbeat->write(hb);
}

void Service::spin(std::chrono::milliseconds period, const std::function<void()>& step) {
  auto next = std::chrono::steady_clock::now();
  while (!stopping()) {
    step();
    const auto now = std::chrono::steady_clock::now();
    if (impl_->watchdog_usec > 0 && now - impl_->last_watchdog >= std::chrono::microseconds(impl_->watchdog_usec / 2) &&
        overdueWork().empty()) {
      sd_notify(0, "WATCHDOG=1");
      impl_->last_watchdog = now;
    }
    next += period;
    if (next < now) next = now;  // a slow step does not cause a burst of catch-up steps
    std::unique_lock<std::mutex> lock(impl_->mutex);
    impl_->wake.wait_until(lock, next, [this] { return stopping(); });
  }
}

void Service::requestStop(int exit_code) {
  if (stop_.exchange(true)) return;
  exit_code_ = exit_code;
  sd_notify(0, "STOPPING=1");
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
  }
  impl_->wake.notify_all();
  impl_->heartbeat_wake.notify_all();
  clock_->wakeup();
}

struct SignalGuard::Impl {
  sigset_t set{};
  std::atomic<bool> done{false};
  std::mutex mutex;
  Service* service = nullptr;
  std::thread thread;
};

SignalGuard::SignalGuard() : impl_(std::make_unique<Impl>()) {
  sigemptyset(&impl_->set);
  sigaddset(&impl_->set, SIGINT);
  sigaddset(&impl_->set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &impl_->set, nullptr);
  impl_->thread = std::thread([impl = impl_.get()] {
    const timespec timeout{0, 100'000'000};
    while (!impl->done) {
      const int sig = sigtimedwait(&impl->set, nullptr, &timeout);
      if (sig != SIGINT && sig != SIGTERM) continue;
      std::lock_guard<std::mutex> lock(impl->mutex);
      if (impl->service) {
        spdlog::info("signal {}: stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
        impl->service->requestStop();
      } else {
        std::_Exit(128 + sig);  // nothing to stop cleanly yet
      }
    }
  });
}

SignalGuard::~SignalGuard() {
  impl_->done = true;
  impl_->thread.join();
}

void SignalGuard::attach(Service* service) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->service = service;
}

bool Service::restarting() const { return stopping() && exitCode() == kExitSelfHeal; }

namespace {

int runOnce(const std::string& name, int argc, char** argv, const ServiceCommandLine& command_line,
            const NodeFactory& make_node) {
  SignalGuard signals;  // first, so every thread started later inherits the blocked mask
  int exit_code = 0;
  const auto parsed = parseServiceArgs(name, argc, argv, command_line, exit_code);
  if (!parsed) return exit_code;
  const ServiceArgs& args = *parsed;
  core::initLogging(name, args.log_level);
  try {
    auto config = core::Config::fromFile(core::resolveConfigPath(name, args.config));
    for (const auto& o : args.overrides) config.override(o.key, o.value, o.flag, o.list_separator);
    Service service(name, args);
    std::unique_ptr<Node> node = make_node(service, config);
    config.rejectUnknownKeys();
    signals.attach(&service);
    service.ready();
    service.spin(node->period(), [&node] { node->step(); });
    signals.attach(nullptr);
    node.reset();
    spdlog::info("stopped");
    return service.exitCode();
  } catch (const core::ConfigError& e) {
    std::fprintf(stderr, "%s: config error: %s\n", name.c_str(), e.what());
    return kExitConfig;
  } catch (const std::invalid_argument& e) {
    // Bad command-line options or parameters rejected by a node's own validation.
    std::fprintf(stderr, "%s: invalid argument: %s\n", name.c_str(), e.what());
    return kExitConfig;
  } catch (const std::exception& e) {
    spdlog::critical("fatal: {}", e.what());
    return kExitFailure;
  }
}

}  // namespace

int runService(const std::string& name, int argc, char** argv, const ServiceCommandLine& command_line,
               const NodeFactory& make_node) {
  const int code = runOnce(name, argc, argv, command_line, make_node);
  if (code != kExitSelfHeal) return code;
  // Everything is torn down (participant deleted, shared-memory ports released, state saved);
  // SIGINT/SIGTERM stay blocked, so one arriving now waits for the new image's SignalGuard.
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n > 0) {
    self[n] = '\0';
    execv(self, argv);  // by its own path: exec'd as /proc/self/exe it would be named "exe"
  }
  execv("/proc/self/exe", argv);
  std::fprintf(stderr, "%s: self-heal: cannot re-execute (%s)\n", name.c_str(), std::strerror(errno));
  return kExitFailure;  // systemd restarts it
}

}  // namespace swap::dds
