#!/usr/bin/env bash
# Installs the library into a prefix and builds a separate project against it with
# find_package(story2motion CONFIG REQUIRED).
set -euo pipefail
prefix=$PWD/build/install
rm -rf "$prefix" build/consumer
cmake --install build --prefix "$prefix" >/dev/null
cmake -S tests/consumer -B build/consumer -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build build/consumer
build/consumer/consumer tests/fixtures/bvh/good/minimal.bvh
