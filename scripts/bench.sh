#!/usr/bin/env bash
# Builds the benchmarks (Release, bench/) and runs them, one thread, printing Google Benchmark's
# table (pass --benchmark_format=json for JSON). Not part of CI.
#   scripts/bench.sh [bench_bvh|bench_match|bench_retrieve|...] [google-benchmark flags]
# NATIVE=1 builds for this CPU (-DS2M_NATIVE_ARCH=ON: AVX on x86) in build-native/ instead of the
# portable baseline in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build=build; native=OFF
if [ "${NATIVE:-0}" = 1 ]; then build=build-native; native=ON; fi
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DS2M_BUILD_BENCH=ON -DS2M_NATIVE_ARCH=$native >/dev/null
cmake --build "$build" >/dev/null
for n in 1 2; do
  cmake -DARCHIVE=../shared/data/bandai/ds$n.tar.xz -DDEST=$build/data/ds$n -P tests/unpack.cmake
done
which=${1:-all}; [ $# -gt 0 ] && shift
for b in "$build"/bench/bench_*; do
  [ -x "$b" ] || continue
  [ "$which" = all ] || [ "$(basename "$b")" = "$which" ] || continue
  echo "== $(basename "$b")" >&2
  "$b" --benchmark_min_time=0.5 "$@"
done
