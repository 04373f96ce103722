#!/usr/bin/env bash
# The in-browser benchmark (issue 10): builds the program (build/bin/s2m, for the native comparison),
# the embind module and the web demo (web_demo/dist/), then runs bench/browser_bench.mjs in headless
# Chromium: the page's time to the first motion, the built-in story per blending choice, our WASM
# transformer kernels against onnxruntime-web on the same model and windows, and the program on the
# same story. Prints the JSON on stdout (progress on stderr). Not part of CI: time it on a quiet machine.
#   scripts/bench-browser.sh [--runs N] [--network-runs N]
set -euo pipefail
cd "$(dirname "$0")/.."
export JOBS=${JOBS:-$(nproc)}
scripts/setup.sh >&2
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$JOBS" --target s2m_cli >&2
if [ ! -d web_demo/node_modules/playwright-core ] || [ ! -d web_demo/node_modules/vite ]; then
  npm --prefix web_demo ci --no-audit --no-fund --loglevel=error >&2
fi
bash scripts/stages/50-wasm.sh --module-only >&2
npm --prefix web_demo run build --silent >&2
node bench/browser_bench.mjs --s2m build/bin/s2m "$@"
