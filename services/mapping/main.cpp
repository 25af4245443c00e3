// swap_mapping: the volumetric map over DDS (`swap_mapping --help`).
#include "core/heap.hpp"
#include "dds/service.hpp"
#include "mapping/mapping_node.hpp"

int main(int argc, char** argv) {
  swap::core::useHugePageHeap(argv);  // the map's nodes: see core/heap.hpp
  return swap::dds::runService<swap::mapping::MappingNode>(
      "swap_mapping", argc, argv,
      {"swap_mapping: the volumetric map (OctoMap) from the segmented lidar clouds, published as "
       "deltas and snapshots",
       {{"--world", "bounds_world", "exploration bounds from this simulated world file"},
        {"--state-dir", "state_dir", "the map is persisted here and restored at start"},
        {"--export-bt", "export_bt", "write the map as an OctoMap .bt file on stop"},
        {"--sensor", "sensor",
         "the range sensor: a preset of <data dir>/sensors/ (os0-128, vlp-16, d455, ...) or a file"}}});
}
