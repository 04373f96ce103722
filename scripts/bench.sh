#!/usr/bin/env bash
# Builds the benchmarks (Release, bench/) and runs them, one thread, printing Google Benchmark's
# table (pass --benchmark_format=json for JSON). Not part of CI.
#   scripts/bench.sh [bench_bvh|bench_match|...] [google-benchmark flags]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DS2M_BUILD_BENCH=ON >/dev/null
cmake --build build >/dev/null
cmake -DARCHIVE=../shared/data/bandai/ds1.tar.xz -DDEST=build/data/ds1 -P tests/unpack.cmake
which=${1:-all}; [ $# -gt 0 ] && shift
for b in build/bench/bench_*; do
  [ -x "$b" ] || continue
  [ "$which" = all ] || [ "$(basename "$b")" = "$which" ] || continue
  echo "== $(basename "$b")" >&2
  "$b" --benchmark_min_time=0.5 "$@"
done
