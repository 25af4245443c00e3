#include "ground/recording_loader.hpp"

#include <map>
#include <stdexcept>

#include "dds/type_support.hpp"
#include "mcap/mcap.hpp"
#include "swap_msgs/evalPubSubTypes.h"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/plannerPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"

namespace swap::ground {
namespace {

/// Decodes a recorded sample of type PubSubType and hands it to the view; counts what is refused.
template <class PubSubType, class Apply>
void feed(const std::vector<uint8_t>& bytes, RecordingLoad& load, Apply&& apply) {
  std::string why;
  if (auto m = dds::decodeChecked<PubSubType>(bytes, &why)) {
    why = apply(*m);
    if (why.empty()) return ++load.fed, void();
  }
  ++load.refused;
  if (load.first_refusal.empty()) load.first_refusal = why;
}

}  // namespace

RecordingLoad loadRecording(const std::filesystem::path& file, MissionView& view) {
  mcap::Reader reader(file.string());  // mcap::Error: not MCAP
  view.setSource("replay", file.string());
  RecordingLoad load;
  std::map<uint16_t, std::string> types;  // channel -> its schema's (DDS type) name
  mcap::Message m;
  try {
    while (reader.next(m)) {
      auto type = types.find(m.channel_id);
      if (type == types.end()) {
        const auto& ch = reader.channels().at(m.channel_id);
        const auto schema = reader.schemas().find(ch.schema_id);
        type = types.emplace(m.channel_id, schema == reader.schemas().end() ? "" : schema->second.name).first;
      }
      const std::string& t = type->second;
      const auto none = [](const auto&) { return std::string(); };
      using namespace msgs;
      if (t == "swap::msgs::mission::MissionStatus")
        feed<mission::MissionStatusPubSubType>(m.data, load, [&](const auto& s) { return view.onStatus(s), std::string(); });
      else if (t == "swap::msgs::vehicle::VehicleState")
        feed<vehicle::VehicleStatePubSubType>(m.data, load, [&](const auto& v) { return view.onVehicle(v), std::string(); });
      else if (t == "swap::msgs::eval::EvalMetrics")
        feed<eval::EvalMetricsPubSubType>(m.data, load, [&](const auto& e) { return view.onMetrics(e), std::string(); });
      else if (t == "swap::msgs::semantic::SemanticMesh")
        feed<semantic::SemanticMeshPubSubType>(m.data, load, [&](const auto& s) { return view.onMesh(s); });
      else if (t == "swap::msgs::planner::PlanResult")
        feed<planner::PlanResultPubSubType>(m.data, load, [&](const auto& p) { return view.onPlan(p), std::string(); });
      else if (t == "swap::msgs::mapping::MapSnapshot")
        feed<mapping::MapSnapshotPubSubType>(m.data, load, [&](const auto& s) { return view.onMapSnapshot(s); });
      else if (t == "swap::msgs::mapping::MapUpdate")
        feed<mapping::MapUpdatePubSubType>(m.data, load, [&](const auto& u) { return view.onMapUpdate(u); });
      else
        (void)none, ++load.skipped;  // topics the page does not show (clouds, clock, the 3D scene, ...)
    }
  } catch (const mcap::Error& e) {
    load.stopped = e.what();  // corrupt: what came before it is shown
  }
  load.truncated = reader.truncated();
  return load;
}

}  // namespace swap::ground
