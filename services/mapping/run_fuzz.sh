#!/bin/sh
# Builds the mapping fuzz target with clang++ directly (needs only OctoMap) and runs it for a
# bounded time. Exit status is non-zero if the build fails or the fuzzer finds a crash, a hang
# (> 1 s per input) or more than 256 MB of memory.
#
#   services/mapping/run_fuzz.sh SECONDS [WORKDIR]
set -eu
seconds=${1:?usage: run_fuzz.sh SECONDS [WORKDIR]}
here=$(cd "$(dirname "$0")" && pwd)
work=${2:-${TMPDIR:-/tmp}/swap_mapping_fuzz}
mkdir -p "$work/corpus"
cxx=${CXX_FUZZ:-clang++}

"$cxx" -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$here/.." -I"$here/../../common" \
  "$here/mapping_fuzz.cpp" "$here/cloud_filter.cpp" "$here/integrator.cpp" \
  "$here/../../common/map/voxel_types.cpp" "$here/../../common/map/map_codec.cpp" "$here/../../common/core/file.cpp" "$here/../../common/core/crc32.cpp" \
  "$here/../../common/core/params.cpp" -loctomap -loctomath -lpthread -o "$work/mapping_fuzz"

cd "$work"
# The kept seeds (fuzz_corpus/: random bytes of 1-8 KiB, from a fixed seed) give the cloud path
# hundreds of points from the first run on; libFuzzer adds what it finds to $work/corpus.
# -max_total_time bounds the run; a crash leaves crash-* files and a non-zero exit status.
# Every input within 1 s and 256 MB (ASan's quarantine of freed memory kept small so that it
# does not count against that).
ASAN_OPTIONS=${ASAN_OPTIONS:-quarantine_size_mb=16} \
./mapping_fuzz -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -max_len=16384 -len_control=0 -timeout=1 -rss_limit_mb=256 \
  -print_final_stats=1 corpus "$here/fuzz_corpus"
