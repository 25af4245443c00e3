#!/bin/sh
# Builds the file-parser fuzz target (tests/fuzz/parsers_fuzz.cpp) with clang++ directly (Eigen,
# nlohmann-json, yaml-cpp and, for PCD, PCL's reader) and runs it for a bounded time from the corpus kept in
# tests/fuzz/corpus/parsers. Non-zero exit if the build fails or the fuzzer finds a crash, a hang
# (> 1 s per input) or more than 256 MB of memory.
#
#   tests/fuzz/run_parsers_fuzz.sh SECONDS WORKDIR GENERATED   (GENERATED: the build's generated/, for the IDL's enum names)
set -eu
seconds=${1:?usage: run_parsers_fuzz.sh SECONDS WORKDIR GENERATED}
here=$(cd "$(dirname "$0")" && pwd)
src=$here/../../services
common=$here/../../common
work=${2:?usage: run_parsers_fuzz.sh SECONDS WORKDIR GENERATED}
generated=${3:?usage: run_parsers_fuzz.sh SECONDS WORKDIR GENERATED}
mkdir -p "$work/corpus"
cxx=${CXX_FUZZ:-clang++}

"$cxx" -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$src" -I"$common" -I"$generated" -I/usr/include/eigen3 -I/usr/include/pcl-1.13 \
  "$here/parsers_fuzz.cpp" "$common/io/ply.cpp" "$common/io/mesh_file.cpp" "$common/io/cloud_file.cpp" "$common/io/cloud_pcd.cpp" "$src/sim/world.cpp" "$src/sim/shapes.cpp" "$src/sim/types.cpp" "$src/meshing/ply_io.cpp" \
  "$src/meshing/cloud_journal.cpp" "$src/meshing/mesh.cpp" "$src/meshing/coverage.cpp" "$src/meshing/subsampler.cpp" \
  "$src/supervisor/mission_checkpoint.cpp" "$src/supervisor/mission_state_machine.cpp" "$src/supervisor/mission_types.cpp" \
  "$src/supervisor/mission_state.cpp" "$src/supervisor/timeline.cpp" "$src/supervisor/service_watch.cpp" "$src/supervisor/plan_exchange.cpp" \
  "$src/supervisor/mission_budget.cpp" "$src/supervisor/semantic_scheduler.cpp" "$src/supervisor/mission_status.cpp" "$src/supervisor/flown_path.cpp" "$generated/swap_msgs/enum_names.cpp" \
  "$src/sim/sim_checkpoint.cpp" "$common/core/file.cpp" "$common/core/json_state.cpp" "$common/core/crc32.cpp" "$common/core/params.cpp" -lpcl_io -lpcl_filters -lpcl_common -lyaml-cpp -o "$work/parsers_fuzz"

cd "$work"
# The kept corpus seeds every parser with a valid file; libFuzzer adds what it finds to $work/corpus.
# A fixed random seed (FUZZ_SEED) makes the CI run the one explored here first.
# ASan's quarantine of freed memory (256 MB by default) would count against the 256 MB limit.
ASAN_OPTIONS=${ASAN_OPTIONS:-quarantine_size_mb=16} ./parsers_fuzz -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -max_len=65536 -timeout=1 -rss_limit_mb=256 \
  -print_final_stats=1 corpus "$here/corpus/parsers"
