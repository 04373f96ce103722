#!/usr/bin/env bash
# The suite again under AddressSanitizer + UndefinedBehaviorSanitizer.
# -Og -g1 (line tables: reports still name file and line) compiles in less than half the time
# of -O1 -g, which made this the longest stage of CI; the tests run about 25% longer (README, "Tests").
set -euo pipefail
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DS2M_SANITIZE=address,undefined \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-Og -g1" >/dev/null
cmake --build build-asan -j "$JOBS"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$JOBS"
