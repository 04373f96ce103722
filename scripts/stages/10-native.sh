#!/usr/bin/env bash
# Native Release build, warnings as errors, and the whole doctest/ctest suite.
set -euo pipefail
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DS2M_WERROR=ON -DS2M_BUILD_BENCH=ON >/dev/null
cmake --build build -j "$JOBS"
ctest --test-dir build --output-on-failure -j "$JOBS"
