#include "sim/sim_checkpoint.hpp"

#include "core/file.hpp"
#include "core/json_state.hpp"

namespace swap::sim {

namespace {

using nlohmann::json;
using Field = core::JsonField;

constexpr const char* kFormat = "swap-sim-checkpoint";
constexpr std::size_t kMaxFileBytes = std::size_t(512) << 20;
constexpr uint64_t kMaxSurfaceElements = uint64_t(1) << 24;  // 840k m^2 of semantic surface at 0.05 m^2

json runs(const std::vector<uint32_t>& ascending) {
  json out = json::array();
  for (size_t i = 0; i < ascending.size();) {
    size_t j = i + 1;
    while (j < ascending.size() && ascending[j] == ascending[j - 1] + 1) ++j;
    out.push_back({ascending[i], j - i});
    i = j;
  }
  return out;
}

std::vector<uint32_t> runs(const Field& f, uint64_t limit) {
  std::vector<uint32_t> out;
  uint64_t next = 0;  // runs ascend and do not overlap
  for (size_t i = 0, n = f.size(); i < n; ++i) {
    const Field r = f.at(i);
    r.size(2);
    const uint64_t first = r.at(0).count(limit), count = r.at(1).count(limit);
    if (first < next || count == 0 || first + count > limit)
      r.fail("runs must ascend, not overlap and stay below " + std::to_string(limit));
    for (uint64_t k = first; k < first + count; ++k) out.push_back(static_cast<uint32_t>(k));
    next = first + count;
  }
  return out;
}

}  // namespace

std::string encodeSimCheckpoint(const SimCheckpoint& cp) {
  const auto& v = cp.vehicle;
  json samples = json::array();
  for (const auto& s : cp.samples) samples.push_back({s.t_s, s.coverage_fraction, s.distance_m, s.collisions});
  const json doc = {
      {"format", kFormat},
      {"version", kSimCheckpointVersion},
      {"world", cp.world},
      {"surface_elements", cp.surface_elements},
      {"taken_at_s", cp.taken_at_s},
      {"resume_at_s", cp.resume_at_s},
      {"vehicle",
       {{"pose", {v.pose.x, v.pose.y, v.pose.z, v.pose.yaw}},
        {"camera_pitch", v.camera_pitch},
        {"distance_flown_m", v.distance_flown_m},
        {"collisions", v.collisions},
        {"in_collision", v.in_collision}}},
      {"scan_seq", cp.scan_seq},
      {"state_seq", cp.state_seq},
      {"next_s", {cp.next_scan_s, cp.next_frame_s, cp.next_state_s}},
      {"explored_volume_m3", cp.explored_volume_m3},
      {"seen_runs", runs(cp.seen)},
      {"samples", samples}};
  return doc.dump() + "\n";
}

SimCheckpoint decodeSimCheckpoint(const std::string& text) {
  const json doc = core::parseJson(text);
  const Field root(doc, "checkpoint");
  core::checkFormat(root, kFormat, kSimCheckpointVersion);
  SimCheckpoint cp;
  cp.world = root["world"].text();
  cp.surface_elements = root["surface_elements"].count(kMaxSurfaceElements);
  cp.taken_at_s = root["taken_at_s"].number();
  cp.resume_at_s = root["resume_at_s"].number();
  if (cp.resume_at_s < cp.taken_at_s) root["resume_at_s"].fail("must not be before taken_at_s");
  const Field v = root["vehicle"];
  const Field pose = v["pose"];
  pose.size(4);
  cp.vehicle.pose = {pose.at(0).number(), pose.at(1).number(), pose.at(2).number(), pose.at(3).number()};
  cp.vehicle.time_s = cp.resume_at_s;
  cp.vehicle.camera_pitch = v["camera_pitch"].number();
  cp.vehicle.distance_flown_m = v["distance_flown_m"].number();
  cp.vehicle.collisions = static_cast<uint32_t>(v["collisions"].count(UINT32_MAX));
  cp.vehicle.in_collision = v["in_collision"].boolean();
  cp.scan_seq = root["scan_seq"].count();
  cp.state_seq = root["state_seq"].count();
  const Field next = root["next_s"];
  next.size(3);
  cp.next_scan_s = next.at(0).number();
  cp.next_frame_s = next.at(1).number();
  cp.next_state_s = next.at(2).number();
  cp.explored_volume_m3 = root["explored_volume_m3"].number();
  cp.seen = runs(root["seen_runs"], cp.surface_elements);
  const Field samples = root["samples"];
  for (size_t i = 0, n = samples.size(); i < n; ++i) {
    const Field s = samples.at(i);
    s.size(4);
    cp.samples.push_back({s.at(0).number(), s.at(1).number(), s.at(2).number(),
                          static_cast<uint32_t>(s.at(3).count(UINT32_MAX))});
  }
  return cp;
}

void saveSimCheckpoint(const std::string& path, const SimCheckpoint& checkpoint) {
  core::writeFileAtomically(path, encodeSimCheckpoint(checkpoint));
}

std::optional<SimCheckpoint> loadSimCheckpoint(const std::string& path) {
  return core::loadStateFile(path, kMaxFileBytes, decodeSimCheckpoint);
}

}  // namespace swap::sim
