// swap_mesh_probe: prints, after listening for a while, the latest accumulated point count and
// face count of every semantic mesh on `swap/semantic/mesh` as
// `semantic ID points N faces F inspected I` (I: faces the camera inspected).
//
//   swap_mesh_probe [--seconds S]

#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "core/cli.hpp"
#include "dds/endpoints.hpp"
#include "swap_msgs/semanticPubSubTypes.h"

int main(int argc, char** argv) {
  CLI::App app("swap_mesh_probe: the latest point, face and inspected-face counts of every semantic mesh",
               "swap_mesh_probe");
  double seconds = 5;
  app.add_option("--seconds", seconds, "[s] listen this long")->check(swap::core::positiveNumber())->capture_default_str();
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  namespace sd = swap::dds;
  sd::ParticipantOptions options;
  options.name = "swap_mesh_probe";
  sd::Participant participant(options);
  std::mutex mutex;
  struct Latest {
    uint64_t revision = 0;
    uint32_t points = 0;
    size_t faces = 0, inspected = 0;
  };
  std::map<uint16_t, Latest> latest;
  sd::Reader<swap::msgs::semantic::SemanticMeshPubSubType> reader(
      participant, sd::topics::kSemanticMesh, [&](const swap::msgs::semantic::SemanticMesh& m, const sd::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        auto& slot = latest[m.semantic_id()];
        if (m.revision() < slot.revision) return;
        size_t inspected = 0;
        for (const bool f : m.face_inspected()) inspected += f;
        slot = {m.revision(), m.point_count(), m.faces().size(), inspected};
      });
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [id, v] : latest)
    std::printf("semantic %u points %u faces %zu inspected %zu\n", id, v.points, v.faces, v.inspected);
  return latest.empty() ? 1 : 0;
}
