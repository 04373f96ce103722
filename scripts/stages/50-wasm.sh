#!/usr/bin/env bash
# The WebAssembly build (Debian's Emscripten): the portable test suites and the embind module
# s2m_wasm, built with -O3 -msimd128 -fexceptions (cmake/S2MEmscripten.cmake) into build-wasm/, and
# every test run under node by ctest.
#   scripts/stages/50-wasm.sh                 configure, build everything, run ctest
#   scripts/stages/50-wasm.sh --module-only   configure and build only the s2m_wasm module (what
#                                             web_demo's build runs when the module is missing)
set -euo pipefail
cd "$(dirname "$0")/../.."
JOBS=${JOBS:-$(nproc)}

module_only=0
case "${1:-}" in
  --module-only) module_only=1 ;;
  "") ;;
  *) echo "usage: $0 [--module-only]" >&2; exit 2 ;;
esac

# Debian's emcc needs acorn & co. from Debian's node modules.
export NODE_PATH=/usr/share/nodejs
for tool in emcmake emcc node; do
  command -v "$tool" >/dev/null || { echo "50-wasm: $tool not found (scripts/setup.sh installs it)" >&2; exit 1; }
done

build=${S2M_WASM_BUILD_DIR:-build-wasm}   # prepare-wasm.mjs passes its S2M_WASM_BUILD_DIR
overlay=$(scripts/emscripten-overlay.sh "$build/overlay")

# node 20 rejects the flag Emscripten's default emulator command adds, and its global fetch()
# breaks loading the .wasm of a test binary: give the emulator explicitly.
emcmake cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DS2M_BUILD_TOOLS=OFF -DS2M_BUILD_WASM=ON \
  -DCMAKE_FIND_ROOT_PATH="$overlay" \
  -DCMAKE_CROSSCOMPILING_EMULATOR="/usr/bin/node;--no-experimental-fetch" >/dev/null

if [ "$module_only" -eq 1 ]; then
  cmake --build "$build" -j "$JOBS" --target s2m_wasm
  exit 0
fi
cmake --build "$build" -j "$JOBS"
ctest --test-dir "$build" --output-on-failure -j "$JOBS"
