// swapctl: the DDS-speaking ground tool.
//
// (`swapctl --help`, `swapctl SUBCOMMAND --help`)
//   swapctl status [--timeout S]              mission mode, semantics, services
//   swapctl watch [--until-done] [--plain]    live view with a progress bar
//   swapctl start|pause|resume|abort|home     mission commands
//   swapctl export DIR [--timeout S]          meshes (PLY by viewing distance), map (.bt),
//                                             flown path, coverage and timeline CSV
//
// Domain and DDS profile as for the services: $SWAP_DOMAIN_ID, --domain N.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/cli.hpp"
#include "core/config.hpp"
#include "dds/endpoints.hpp"
#include "dds/mission_command.hpp"
#include "map/map_replica.hpp"
#include "meshing/ply_io.hpp"
#include "recording.hpp"
#include "swap_msgs/evalPubSubTypes.h"
#include "swap_msgs/healthPubSubTypes.h"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/enum_names.hpp"

namespace swap {
namespace {

using namespace std::chrono_literals;

/// Text from a sample, fit for a terminal: control characters (escape sequences) become '?'.
std::string shown(std::string text) {
  for (auto& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return text;
}

volatile std::sig_atomic_t g_interrupted = 0;

// A CSV field in quotes, inner quotes doubled (RFC 4180).
std::string csvQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// Names from the IDL's one table (swap_msgs/enum_names.hpp).
const char* modeName(msgs::mission::MissionMode m) { return msgs::name(m).data(); }
const char* phaseName(msgs::mission::SemanticPhase p) { return msgs::name(p).data(); }

/// Last heartbeat per service, with when it came.
using Heartbeats = std::map<std::string, std::pair<msgs::health::Heartbeat, std::chrono::steady_clock::time_point>>;

/// Everything the tool listens to, collected from the latched and live topics.
struct Listener {
  explicit Listener(dds::Participant& p)
      : status(p, dds::topics::kMissionStatus,
               [this](const msgs::mission::MissionStatus& s, const dds::fdds::SampleInfo&) {
                 std::lock_guard<std::mutex> l(mutex);
                 last_status = s;
               }),
        metrics(p, dds::topics::kEvalMetrics,
                [this](const msgs::eval::EvalMetrics& m, const dds::fdds::SampleInfo&) {
                  std::lock_guard<std::mutex> l(mutex);
                  last_metrics = m;
                }),
        health(p, dds::topics::kHealth, [this](const msgs::health::Heartbeat& h, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> l(mutex);
          heartbeats[h.service()] = {h, std::chrono::steady_clock::now()};
        }) {}

  std::mutex mutex;
  std::optional<msgs::mission::MissionStatus> last_status;
  std::optional<msgs::eval::EvalMetrics> last_metrics;
  Heartbeats heartbeats;
  dds::Reader<msgs::mission::MissionStatusPubSubType> status;
  dds::Reader<msgs::eval::EvalMetricsPubSubType> metrics;
  dds::Reader<msgs::health::HeartbeatPubSubType> health;
};

std::string bar(double fraction, int width) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int full = static_cast<int>(std::round(fraction * width));
  return "[" + std::string(full, '#') + std::string(width - full, '.') + "]";
}

/// What status() and command() return when they heard nothing and another participant may
/// (see freshParticipants).
constexpr int kHeardNothing = -1;

// status() and command() wait `wait_s` with participant `p`; unless it is the `last` one, hearing
// nothing returns kHeardNothing, else an error naming the whole `timeout_s`.
int status(dds::Participant& p, double wait_s, bool last, double timeout_s) {
  Listener l(p);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (std::chrono::steady_clock::now() < deadline && !g_interrupted) {
    {
      std::lock_guard<std::mutex> lock(l.mutex);
      if (l.last_status && std::chrono::steady_clock::now() > deadline - std::chrono::duration<double>(wait_s) + 1500ms)
        break;
    }
    std::this_thread::sleep_for(50ms);
  }
  std::lock_guard<std::mutex> lock(l.mutex);
  if (!l.last_status) {
    if (!last) return kHeardNothing;
    std::fprintf(stderr, "swapctl: no mission status on domain %d within %.0f s (is swap_supervisor running?)\n",
                 p.domain(), timeout_s);
    return 1;
  }
  const auto& s = *l.last_status;
  std::printf("mode        %s%s\n", modeName(s.mode()),
              s.active_semantic() ? (" (semantic " + std::to_string(s.active_semantic()) + ")").c_str() : "");
  std::printf("time        %.0f / %.0f s  %s\n", s.mission_time(), s.time_budget(),
              bar(s.mission_time() / std::max(1.0, s.time_budget()), 30).c_str());
  std::printf("coverage    %.1f %% of the meshed semantic surface\n", 100 * s.semantic_coverage());
  if (l.last_metrics) std::printf("ground truth %.1f %% of all semantic surface\n", 100 * l.last_metrics->coverage());
  std::printf("explored    %.0f m3, flown %.0f m, planner %.1f s\n", s.explored_volume(), s.distance_flown(),
              s.planner_compute_time());
  for (const auto& sem : s.semantics()) {
    std::printf("semantic %-3u %-13s %5.1f %%  holes %u  %.0f s", sem.semantic_id(), phaseName(sem.phase()),
                100 * sem.coverage(), sem.holes(), sem.time_spent());
    if (sem.sweeps() > 0) std::printf("  sweeps %u", sem.sweeps());
    if (sem.unreachable_faces() > 0) std::printf("  unreachable %u faces", sem.unreachable_faces());
    std::printf("\n");
  }
  if (!s.end_reason().empty()) std::printf("end reason  %s\n", shown(s.end_reason()).c_str());
  for (const auto& [name, hb] : l.heartbeats) {
    const auto state = hb.first.state();
    const char* state_name = state == msgs::health::SERVICE_STARTING   ? "starting"
                             : state == msgs::health::SERVICE_READY    ? "ready"
                             : state == msgs::health::SERVICE_DEGRADED ? "DEGRADED"
                             : state == msgs::health::SERVICE_STOPPING ? "stopping"
                                                                 : "?";
    std::printf("service %-16s pid %-7u %-9s %s", shown(name).c_str(), hb.first.pid(), state_name,
                shown(hb.first.status()).c_str());
    if (hb.first.lag_samples() > 0)
      std::printf("  (sensor lag %.3f s mean, %.3f s max)", hb.first.sensor_lag_mean(), hb.first.sensor_lag_max());
    std::printf("\n");
    if (!hb.first.security().empty()) std::printf("  %s\n", shown(hb.first.security()).c_str());
    if (!hb.first.heard().empty()) {  // DDS-Security: whom it hears (self-healing discovery)
      std::string heard;
      for (const auto& h : hb.first.heard()) heard += (heard.empty() ? "" : ", ") + shown(h);
      std::printf("  hears %s\n", heard.c_str());
    }
    // Samples the service refused on receipt, per topic and sender (dds/validation.hpp).
    if (hb.first.rejected() > 0) std::printf("  refused %llu samples\n", static_cast<unsigned long long>(hb.first.rejected()));
    for (const auto& r : hb.first.rejections())
      std::printf("    refused %-8llu on %-22s from %s: %s\n", static_cast<unsigned long long>(r.count()),
                  shown(r.topic()).c_str(), shown(r.sender()).c_str(), shown(r.last_reason()).c_str());
  }
  std::printf("%s\n", shown(s.detail()).c_str());
  return 0;
}

int watch(dds::Participant& p, bool until_done, bool plain) {
  Listener l(p);
  double last_print = -1;
  while (!g_interrupted) {
    std::this_thread::sleep_for(plain ? 2000ms : 500ms);
    std::lock_guard<std::mutex> lock(l.mutex);
    if (!l.last_status) continue;
    const auto& s = *l.last_status;
    const double gt = l.last_metrics ? l.last_metrics->coverage() : -1;
    char line[256];
    std::snprintf(line, sizeof(line), "%s %6.0f/%.0f s  %-13s sem %-3u coverage %5.1f%%%s  explored %7.0f m3",
                  bar(s.mission_time() / std::max(1.0, s.time_budget()), 24).c_str(), s.mission_time(),
                  s.time_budget(), modeName(s.mode()), s.active_semantic(), 100 * s.semantic_coverage(),
                  gt >= 0 ? (" (truth " + std::to_string(static_cast<int>(std::round(100 * gt))) + "%)").c_str() : "",
                  s.explored_volume());
    if (plain) {
      if (s.mission_time() != last_print) std::printf("%s\n", line);
    } else {
      std::printf("\r%s", line);
    }
    std::fflush(stdout);
    last_print = s.mission_time();
    if (until_done && (s.mode() == msgs::mission::MODE_DONE || s.mode() == msgs::mission::MODE_ABORTED)) break;
  }
  if (!plain) std::printf("\n");
  return 0;
}

// Sends one command and waits for the supervisor's answer in its status (last_command). Exit 0
// only when the command was accepted; a rejected, undeliverable or unanswered command is an error.
int command(dds::Participant& p, const msgs::mission::MissionCommand& c, double wait_s, bool last, double timeout_s) {
  const auto timeout = std::chrono::milliseconds(static_cast<int>(wait_s * 1000));
  std::unique_ptr<dds::Writer<msgs::mission::MissionCommandPubSubType>> writer;
  try {
    writer = std::make_unique<dds::Writer<msgs::mission::MissionCommandPubSubType>>(p, dds::topics::kMissionCommand);
  } catch (const std::exception& e) {
    // With DDS-Security, only identities whose permissions grant it may write mission commands.
    std::fprintf(stderr, "swapctl: this identity may not send mission commands (%s)\n", e.what());
    return 1;
  }
  std::mutex mutex;
  std::condition_variable answered;
  std::optional<msgs::mission::CommandReply> reply;
  const uint64_t id = c.command_id();
  dds::Reader<msgs::mission::MissionStatusPubSubType> status(
      p, dds::topics::kMissionStatus, [&](const msgs::mission::MissionStatus& s, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        if (s.last_command().command_id() == id) {
          reply = s.last_command();
          answered.notify_all();
        }
      });
  if (!writer->waitForReaders(1, timeout) || !status.waitForWriters(1, timeout)) {
    if (!last) return kHeardNothing;
    std::fprintf(stderr,
                 "swapctl: no supervisor accepts mission commands on domain %d within %.0f s "
                 "(none running, or this identity is not authorised)\n",
                 p.domain(), timeout_s);
    return 1;
  }
  std::unique_lock<std::mutex> lock(mutex);
  if (!dds::sendUntilAnswered(*writer, c, lock, answered, [&] { return reply.has_value(); }, timeout)) {
    if (!last) return kHeardNothing;
    std::fprintf(stderr, "swapctl: the supervisor did not answer the command within %.0f s\n", timeout_s);
    return 1;
  }
  if (!reply->accepted()) {
    std::fprintf(stderr, "swapctl: command rejected: %s\n", reply->reason().c_str());
    return 1;
  }
  std::printf("accepted (as %s)\n", reply->issuer().c_str());
  return 0;
}

/// Runs `attempt(participant, seconds, last)` until it hears what it needs. Under DDS-Security a
/// participant that Fast DDS 2.9.1's secure discovery race left without data never hears the
/// mission, and a new participant (new GUID, new handshakes) does: after 10 s of silence the
/// tool tries again with one, within its timeout, each new one given twice as long (handshakes
/// with every service take longer than 10 s on a loaded host). Without security, one participant.
template <class Attempt>
int freshParticipants(const dds::ParticipantOptions& options, double timeout_s, Attempt attempt) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  double window = 10.0;
  for (int n = 1;; ++n, window *= 2) {
    dds::Participant p(options);
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    const bool last = !p.secure() || left < 2 * window;
    const int code = attempt(p, last ? std::max(left, 0.1) : window, last);
    if (code != kHeardNothing || last) return code;
    std::fprintf(stderr,
                 "swapctl: not all heard in %.0f s: a new DDS participant (%d; Fast DDS 2.9.1's secure "
                 "discovery race)\n",
                 window, n + 1);
  }
}

// One received mesh as meshes/semantic_<id>.ply; false (and a message) when it is skipped.
bool writeMesh(const std::filesystem::path& dir, uint16_t id, const msgs::semantic::SemanticMesh& m) {
  // A received mesh is outside input: a face naming a vertex the mesh does not have, or a
  // non-finite vertex, makes the whole mesh unexportable rather than crashing the tool.
  const size_t n = m.vertices().size();
  const bool faces_ok = std::all_of(m.faces().begin(), m.faces().end(), [n](const auto& f) {
    return f.v0() < n && f.v1() < n && f.v2() < n;
  });
  const bool vertices_ok = std::all_of(m.vertices().begin(), m.vertices().end(), [](const auto& v) {
    return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
  });
  if (!faces_ok || !vertices_ok) {
    std::fprintf(stderr, "swapctl: mesh %u skipped: %s\n", id,
                 !faces_ok ? "a face refers to a vertex it does not have" : "a vertex is not finite");
    return false;
  }
  meshing::Mesh mesh;
  for (const auto& v : m.vertices()) mesh.vertices.emplace_back(v.x(), v.y(), v.z());
  for (const auto& f : m.faces()) mesh.faces.push_back({f.v0(), f.v1(), f.v2()});
  meshing::computeFaceNormals(mesh);
  meshing::FaceCoverage coverage;
  coverage.reset(mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size() && f < m.face_inspected().size(); ++f) {
    coverage.inspected[f] = m.face_inspected()[f];
    if (f < m.face_best_distance().size()) coverage.best_distance_m[f] = m.face_best_distance()[f];
  }
  const auto file = dir / "meshes" / ("semantic_" + std::to_string(id) + ".ply");
  meshing::writeMeshPly(file.string(), mesh, &coverage, 7.0f);
  std::printf("mesh %u: %zu faces -> %s\n", id, mesh.faces.size(), file.c_str());
  return true;
}

// The snapshot's octree as map.bt; false (and a message) when it does not decode.
bool writeMap(const std::filesystem::path& dir, const msgs::mapping::MapSnapshot& snapshot) {
  try {
    const auto tree = map::deserializeTree(snapshot.octree());
    const auto file = dir / "map.bt";
    tree->writeBinary(file.string());
    std::printf("map: %zu nodes -> %s\n", tree->size(), file.c_str());
    return true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swapctl: map snapshot rejected: %s\n", e.what());
    return false;
  }
}

// path.csv, coverage.csv and timeline.csv of a status.
void writeStatusCsv(const std::filesystem::path& dir, const msgs::mission::MissionStatus& s) {
  std::ofstream path(dir / "path.csv");
  // As swap_sim --path reads it: the flown trajectory with the camera's pitch.
  path << "x,y,z,yaw,pitch\n";
  for (const auto& w : s.flown_path())
    path << w.x() << "," << w.y() << "," << w.z() << "," << w.yaw() << "," << w.camera_pitch() << "\n";
  std::ofstream cov(dir / "coverage.csv");
  cov << "mission_time_s,semantic_coverage_percent,explored_volume_m3\n";
  for (const auto& h : s.history())
    cov << h.mission_time() << "," << 100 * h.semantic_coverage() << "," << h.explored_volume() << "\n";
  std::ofstream timeline(dir / "timeline.csv");
  timeline << "mission_time_s,mode,semantic,reason\n";
  for (const auto& m : s.timeline())
    timeline << m.time_ns() * 1e-9 << "," << modeName(m.mode()) << "," << m.semantic_id() << ","
             << csvQuoted(m.reason()) << "\n";
}

// What mission.json holds: the status' figures, its semantics and the services' lag.
nlohmann::json missionJson(const msgs::mission::MissionStatus& s, const Heartbeats& heartbeats) {
  nlohmann::json by_behaviour = nlohmann::json::object();
  for (size_t i = 0; i < s.compute_time_by_behaviour().size() && i < static_cast<size_t>(msgs::kCountBehaviour); ++i)
    by_behaviour[std::string(msgs::name(static_cast<msgs::planner::Behaviour>(i)))] = s.compute_time_by_behaviour()[i];
  // Each service's lag behind the sensor (heartbeats), the real-time check of a mission.
  nlohmann::json services = nlohmann::json::object();
  for (const auto& [name, hb] : heartbeats)
    services[name] = {{"host", hb.first.host()},
                      {"sensor_lag_mean_s", hb.first.sensor_lag_mean()},
                      {"sensor_lag_max_s", hb.first.sensor_lag_max()},
                      {"lag_samples", hb.first.lag_samples()},
                      {"rejected", hb.first.rejected()},
                      {"security", hb.first.security()}};
  nlohmann::json semantics = nlohmann::json::array();
  for (const auto& sem : s.semantics())
    semantics.push_back({{"id", sem.semantic_id()},
                         {"phase", phaseName(sem.phase())},
                         {"mesh_coverage", sem.coverage()},
                         {"holes", sem.holes()},
                         {"time_spent_s", sem.time_spent()},
                         {"unreachable_faces", sem.unreachable_faces()},
                         {"residual_sweeps", sem.sweeps()},
                         {"tours", sem.tours()},
                         {"negative_gain_tours", sem.negative_gain_tours()},
                         {"note", sem.note()}});
  const nlohmann::json mission = {{"mode", modeName(s.mode())},
                                  {"mission_time_s", s.mission_time()},
                                  {"distance_flown_m", s.distance_flown()},
                                  {"explored_volume_m3", s.explored_volume()},
                                  {"mesh_coverage", s.semantic_coverage()},
                                  {"planner_compute_time_s", s.planner_compute_time()},
                                  {"compute_time_s_by_behaviour", by_behaviour},
                                  {"end_reason", s.end_reason()},
                                  {"semantics", semantics},
                                  {"services", services}};
  return mission;
}

// Waits `wait_s` with participant `p` for the mission's latched state; unless it is the `last`
// participant, an incomplete one (no status, no map, or fewer meshes than the status says are
// meshed) returns kHeardNothing, for a new participant to try: under DDS-Security one pair that
// Fast DDS 2.9.1's discovery race left silent would otherwise cost the export that part.
int exportAll(dds::Participant& p, const std::filesystem::path& dir, double wait_s, bool last) {
  namespace fs = std::filesystem;
  std::mutex mutex;
  std::map<uint16_t, msgs::semantic::SemanticMesh> meshes;
  std::optional<msgs::mapping::MapSnapshot> snapshot;
  Listener l(p);
  dds::Reader<msgs::semantic::SemanticMeshPubSubType> mesh_reader(
      p, dds::topics::kSemanticMesh, [&](const msgs::semantic::SemanticMesh& m, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        meshes[m.semantic_id()] = m;
      });
  dds::Reader<msgs::mapping::MapSnapshotPubSubType> map_reader(
      p, dds::topics::kMapSnapshot, [&](const msgs::mapping::MapSnapshot& s, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!snapshot || s.seq() > snapshot->seq()) snapshot = s;
      });
  // Latched topics arrive right after discovery, which a loaded host (or DDS-Security's handshakes)
  // can stretch to seconds, each reader on its own: wait for the status, the map and a mesh of
  // every semantic the status says is meshed; while the status lists any semantic, for the mesh
  // reader to match the meshing service (a merely detected semantic may have a mesh already);
  // then until neither a new mesh, a new mesh writer nor a new service's heartbeat has come for
  // 1.5 s; at most the timeout.
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s));
  auto last_new = Clock::now();
  std::size_t seen = 0;
  bool complete = false;
  while (Clock::now() < deadline && !g_interrupted) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto mesh_writers = static_cast<std::size_t>(mesh_reader.matchedWriters());
    std::scoped_lock lock(mutex, l.mutex);
    if (const auto now_seen = meshes.size() + l.heartbeats.size() + mesh_writers; now_seen != seen)
      seen = now_seen, last_new = Clock::now();
    if (!snapshot || !l.last_status) continue;
    std::size_t meshed = 0;
    for (const auto& s : l.last_status->semantics()) meshed += s.phase() != msgs::mission::SEMANTIC_DETECTED;
    if (!l.last_status->semantics().empty() && mesh_writers == 0) continue;
    complete = meshes.size() >= meshed;
    if (complete && Clock::now() - last_new > std::chrono::milliseconds(1500)) break;
  }
  if (!complete && !last && !g_interrupted) return kHeardNothing;
  fs::create_directories(dir / "meshes");
  std::lock_guard<std::mutex> lock(mutex);
  std::lock_guard<std::mutex> lock2(l.mutex);
  int failures = 0;
  for (const auto& [id, m] : meshes)
    if (!writeMesh(dir, id, m)) ++failures;
  if (snapshot) {
    if (!writeMap(dir, *snapshot)) ++failures;
  } else {
    std::fprintf(stderr, "swapctl: no map snapshot received\n");
  }
  if (l.last_status) {
    const auto& s = *l.last_status;
    writeStatusCsv(dir, s);
    std::ofstream(dir / "mission.json") << missionJson(s, l.heartbeats).dump(1) << "\n";
    std::printf("path (%zu points), coverage (%zu samples), timeline (%zu changes) -> %s\n", s.flown_path().size(),
                s.history().size(), s.timeline().size(), dir.c_str());
  } else {
    std::fprintf(stderr, "swapctl: no mission status received (path, coverage and timeline not written)\n");
  }
  // Partial exports are written, but a skipped mesh or map is an error the caller sees.
  return failures > 0 || (meshes.empty() && !snapshot && !l.last_status) ? 1 : 0;
}

}  // namespace
}  // namespace swap

int main(int argc, char** argv) {
  std::signal(SIGINT, [](int) { swap::g_interrupted = 1; });
  std::signal(SIGTERM, [](int) { swap::g_interrupted = 1; });
  CLI::App app("swapctl: the DDS-speaking ground tool of swap (domain and DDS profile as for the services)", "swapctl");
  app.require_subcommand(1);
  app.fallthrough();  // `swapctl status --domain 5` as well as `swapctl --domain 5 status`
  std::optional<int> domain;
  double timeout_s = 5;
  bool until_done = false, plain = false;
  std::string export_dir;
  // A malformed domain is an error, never a silent 0 (domain 0 is somebody else's robot).
  app.add_option("--domain", domain, "DDS domain (default: $SWAP_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  const auto timeout = [&](CLI::App* sub) {
    sub->add_option("--timeout", timeout_s, "[s] wait this long for the mission")->check(CLI::Range(0.1, 3600.0));
  };
  auto* status = app.add_subcommand("status", "mission mode, semantics, services");
  timeout(status);
  auto* watch = app.add_subcommand("watch", "live view with a progress bar");
  watch->add_flag("--until-done", until_done, "exit when the mission ends");
  watch->add_flag("--plain", plain, "one line per update (no terminal control)");
  auto* exporter = app.add_subcommand("export", "meshes (PLY by viewing distance), map (.bt), path, coverage, timeline");
  exporter->add_option("DIR", export_dir, "output directory (created)")->required();
  timeout(exporter);
  swap::recording::RecordOptions record_options;
  auto* recorder = app.add_subcommand("record", "every topic into FILE (MCAP: tools/swapctl/recording.hpp) until Ctrl-C");
  recorder->add_option("FILE", record_options.path, "recording to write")->required();
  recorder->add_option("--duration", record_options.duration_s, "[s] stop after this long")
      ->check(CLI::Range(0.0, 1e7));
  recorder->add_flag("--until-done", record_options.until_done, "stop when the mission is done or aborted");
  std::string topic_list;
  for (const auto& t : swap::recording::topicNames()) topic_list += (topic_list.empty() ? "" : ", ") + t;
  recorder->add_option("--exclude", record_options.exclude, "topics not to record (of: " + topic_list + ")")
      ->delimiter(',');
  recorder->add_option("--compression", record_options.compression, "of the chunks")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  bool no_scene = false;
  recorder->add_flag("--no-scene", no_scene, "without the 3D scene channels (/scene/*, /tf)");
  swap::recording::PlayOptions play_options;
  auto* player = app.add_subcommand("play", "a recording into the domain, at its recorded pace");
  player->add_option("FILE", play_options.path, "recording to play")->required()->check(CLI::ExistingFile);
  player->add_option("--rate", play_options.rate, "recorded seconds per wall second (0: as fast as possible)")
      ->check(CLI::Range(0.0, 1000.0));
  player->add_option("--discovery", play_options.discovery_s, "[s] wait for readers before the first sample")
      ->check(CLI::Range(0.0, 60.0));
  player->add_option("--linger", play_options.linger_s,
                     "[s] stay after the last sample, so late readers get the latched status, meshes and map")
      ->check(CLI::Range(0.0, 3600.0));
  std::string info_path;
  bool info_json = false;
  auto* info = app.add_subcommand("info", "a recording's channels, message counts and duration (no DDS)");
  info->add_option("FILE", info_path, "MCAP recording")->required()->check(CLI::ExistingFile);
  info->add_flag("--json", info_json, "as JSON");
  using swap::msgs::mission::CommandKind;
  std::map<CLI::App*, CommandKind> command_of;
  for (const char* name : {"start", "pause", "resume", "abort", "home"}) {  // in the order of --help
    const CommandKind kind = swap::dds::missionCommandKinds().at(name);
    auto* sub = app.add_subcommand(name, std::string("mission command: ") + name + " (acknowledged by the supervisor)");
    timeout(sub);
    command_of[sub] = kind;
  }
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  if (info->parsed()) return swap::recording::info(info_path, info_json);
  swap::dds::ParticipantOptions options;
  options.name = "swapctl";
  options.domain = domain;
  try {
    if (status->parsed())
      return swap::freshParticipants(options, timeout_s,
                                     [&](auto& p, double t, bool last) { return swap::status(p, t, last, timeout_s); });
    for (const auto& [sub, kind] : command_of) {
      if (!sub->parsed()) continue;
      const auto c = swap::dds::missionCommand(kind, "swapctl");  // one id: acted on once, whoever sends it
      return swap::freshParticipants(
          options, timeout_s, [&](auto& p, double t, bool last) { return swap::command(p, c, t, last, timeout_s); });
    }
    if (exporter->parsed())
      return swap::freshParticipants(
          options, timeout_s, [&](auto& p, double t, bool last) { return swap::exportAll(p, export_dir, t, last); });
    swap::dds::Participant participant(options);
    if (watch->parsed()) return swap::watch(participant, until_done, plain);

    record_options.scene = !no_scene;
    if (recorder->parsed()) return swap::recording::record(participant, record_options, swap::g_interrupted);
    if (player->parsed()) return swap::recording::play(participant, play_options, swap::g_interrupted);
    return 2;
  } catch (const swap::core::ConfigError& e) {
    // A bad environment or identity (SWAP_DOMAIN_ID, SWAP_DDS_PEERS, DDS-Security files).
    std::fprintf(stderr, "swapctl: config error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swapctl: %s\n", e.what());
    return 1;
  }
}
