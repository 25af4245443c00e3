// swap_mapping: the volumetric map over DDS.
//   swap_mapping [--config F] [--domain N] [--clock wall|sim] [--world W] [--state-dir D] [--export-bt F]
#include "dds/service.hpp"
#include "mapping/mapping_node.hpp"

int main(int argc, char** argv) { return swap::dds::runService<swap::mapping::MappingNode>("swap_mapping", argc, argv); }
