#!/usr/bin/env bash
# Installs every dependency of story2motion on Debian 12: Debian packages (apt) and the web demo's
# npm packages. Idempotent and quick when everything is already there.
#   scripts/setup.sh           what the build, the tests and the demo need
#   scripts/setup.sh --train   also PyTorch, ONNX and OpenBLAS for tools/train/ and bench/nn_compare.sh
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(
  cmake ninja-build g++ pkg-config xz-utils ca-certificates python3   # python3: the fake LLM server of the tests, gen-lexicon.py
  libeigen3-dev libglm-dev nlohmann-json3-dev doctest-dev libfast-float-dev libcli11-dev libxxhash-dev
  libbenchmark-dev libnanoflann-dev libcpp-httplib-dev wordnet-base
  clang libclang-rt-14-dev            # libFuzzer and the sanitizers
  emscripten                          # the WebAssembly build
  chromium                            # headless browser tests (driven by playwright-core)
  blender                             # tests/cli: Blender 3.4 imports our GLB output headless
)
if [ "${1:-}" = "--train" ]; then
  # tools/train/ (/usr/bin/python3): torch 1.13, onnx for the export; without the pthread OpenBLAS torch
  # falls back to the reference BLAS and trains about 14x slower (toolchain notes).
  APT_PACKAGES+=(python3-torch python3-numpy python3-onnx libopenblas0-pthread)
fi

missing=()
for p in "${APT_PACKAGES[@]}"; do
  if [ "$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null)" != "installed" ]; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "setup: node and npm are needed (Node.js 20); install them first" >&2
  exit 1
fi

# npm packages of the web demo (three, vite, playwright-core), from its lock file.
if [ -f web_demo/package-lock.json ]; then
  stamp=web_demo/node_modules/.s2m-lock
  if [ ! -f "$stamp" ] || ! cmp -s web_demo/package-lock.json "$stamp"; then
    echo "setup: npm ci (web_demo)" >&2
    npm --prefix web_demo ci --no-audit --no-fund --loglevel=error >/dev/null
    cp web_demo/package-lock.json "$stamp"
  fi
fi
