// swap_mesh_probe: prints, after listening for a while, the latest accumulated point count and
// face count of every semantic mesh on `swap/semantic/mesh` as `semantic ID points N faces F`.
//
//   swap_mesh_probe [--seconds S]

#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "dds/endpoints.hpp"
#include "swap_msgs/semanticPubSubTypes.h"

int main(int argc, char** argv) {
  double seconds = 5;
  for (int i = 1; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--seconds") seconds = std::atof(argv[i + 1]);
  namespace sd = swap::dds;
  sd::ParticipantOptions options;
  options.name = "swap_mesh_probe";
  sd::Participant participant(options);
  std::mutex mutex;
  std::map<uint16_t, std::pair<uint64_t, std::pair<uint32_t, size_t>>> latest;  // revision, (points, faces)
  sd::Reader<swap::semantic::SemanticMeshPubSubType> reader(
      participant, sd::topics::kSemanticMesh, [&](const swap::semantic::SemanticMesh& m, const sd::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        auto& slot = latest[m.semantic_id()];
        if (m.revision() >= slot.first) slot = {m.revision(), {m.point_count(), m.faces().size()}};
      });
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [id, v] : latest) std::printf("semantic %u points %u faces %zu\n", id, v.second.first, v.second.second);
  return latest.empty() ? 1 : 0;
}
