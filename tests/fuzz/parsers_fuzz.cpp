// libFuzzer target over every file parser that takes outside input: the first byte picks one,
// the rest is the file. World files and their meshes (OFF, PLY, OBJ), PLY, PCD and XYZ clouds (the
// offline mesher, meshing's persistence), the meshing journal, the supervisor's and the simulator's state files. A parser may refuse its input with its documented exception (std::runtime_error or a
// subclass); anything else (a crash, a sanitizer report, another exception, a hang, memory beyond
// the -rss_limit_mb) is a finding.
//
//   tests/fuzz/run_parsers_fuzz.sh SECONDS
#include "io/cloud_file.hpp"
#include "io/mesh_file.hpp"
#include "meshing/cloud_journal.hpp"
#include "meshing/ply_io.hpp"
#include "sim/sim_checkpoint.hpp"
#include "sim/world.hpp"
#include "supervisor/mission_checkpoint.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {

const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("swap_parsers_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::string file(const std::string& name, const std::string& contents) {
  const auto path = (scratch() / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << contents;
  return path;
}

void parse(uint8_t which, const std::string& text) {
  using namespace swap;
  switch (which % 11) {
    case 0: io::parseOff(text, "fuzz.off"); break;
    case 1: io::parsePlyMesh(text, "fuzz.ply"); break;
    case 2: io::parseObj(text, "fuzz.obj"); break;
    case 3: meshing::readMeshPly(file("mesh.ply", text)); break;
    case 4: io::readCloudFile(file("cloud.ply", text)); break;
    case 5: io::readCloudFile(file("cloud.pcd", text)); break;
    case 6: {
      const auto dir = scratch() / "journal";
      std::filesystem::remove_all(dir);
      std::filesystem::create_directories(dir);
      // The journal's two files, a checkpoint and the journal, split where the first byte says.
      const size_t cut = text.empty() ? 0 : static_cast<uint8_t>(text[0]) * text.size() / 256;
      std::ofstream(dir / "clouds.checkpoint", std::ios::binary) << text.substr(0, cut);
      std::ofstream(dir / "clouds.journal", std::ios::binary) << text.substr(cut);
      meshing::CloudJournal journal(dir);
      journal.replay([](uint32_t, const meshing::OrientedCloud& c) {
        if (c.points.size() != c.view_dirs.size()) std::abort();
      });
      break;
    }
    case 7: supervisor::decodeCheckpoint(text); break;
    case 8: sim::decodeSimCheckpoint(text); break;
    case 9: io::parseXyzCloud(text, "fuzz.xyz"); break;
    default: sim::parseWorld(text, "fuzz.yaml", scratch().string()); break;  // meshes: the files above
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    parse(data[0], text);
  } catch (const std::runtime_error&) {
    // a refusal, as documented
  }
  return 0;
}
