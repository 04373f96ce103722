#!/usr/bin/env bash
# A bounded libFuzzer run of each parser (clang, ASan+UBSan), seeded from the committed fixtures.
# Any crash, sanitizer report, leak, timeout or out-of-memory is a finding and fails the stage.
set -euo pipefail
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DS2M_BUILD_FUZZ=ON -DS2M_BUILD_TESTS=OFF -DS2M_BUILD_TOOLS=OFF >/dev/null
cmake --build build-fuzz -j "$JOBS"
for fuzzer in build-fuzz/tests/fuzz/fuzz_*; do
  [ -x "$fuzzer" ] || continue
  name=$(basename "$fuzzer")
  corpus=build-fuzz/corpus/$name
  mkdir -p "$corpus" build-fuzz/findings
  seeds=tests/fixtures/${name#fuzz_}   # fuzz_NAME is seeded from tests/fixtures/NAME/
  echo "fuzz: $name for ${FUZZ_SECONDS}s (seeds: $seeds)" >&2
  "$fuzzer" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix=build-fuzz/findings/ "$corpus" $seeds 2>build-fuzz/$name.log \
    || { tail -n 60 build-fuzz/$name.log >&2; exit 1; }
  grep -E "stat::number_of_executed_units|cov:" build-fuzz/$name.log | tail -n 2 >&2 || true
done
