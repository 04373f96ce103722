#!/usr/bin/env bash
# scripts/emscripten-overlay.sh DIR
#
# Makes DIR an overlay prefix for `emcmake cmake -DCMAKE_FIND_ROOT_PATH=DIR`. Emscripten's toolchain
# searches packages in find-root mode ONLY, so Debian's header-only packages in /usr are invisible to
# it. The overlay holds:
#   DIR/include/{eigen3,glm,nlohmann,doctest,fast_float,xxhash.h,xxh3.h}  symlinks into /usr/include
#   DIR/share/eigen3/cmake, DIR/lib/cmake/{FastFloat,doctest}, DIR/share/cmake/{nlohmann_json,glm}
#                                                          copies of the packages' CMake configs,
#                                                          patched so that every "/usr" they hard-code
#                                                          points at DIR instead
# so that the imported targets (Eigen3::Eigen, ...) use DIR/include/... and never /usr/include, which
# would pull in the host's glibc headers. Idempotent: rerunning rebuilds the overlay in place.
set -euo pipefail

if [ $# -ne 1 ]; then
  echo "usage: $0 DIR" >&2
  exit 2
fi
mkdir -p "$1"
dir=$(cd "$1" && pwd -P)

# Header folders: name in the overlay -> host folder.
headers=(
  "eigen3:/usr/include/eigen3"
  "glm:/usr/include/glm"
  "nlohmann:/usr/include/nlohmann"
  "doctest:/usr/include/doctest"
  "fast_float:/usr/include/fast_float"
  "xxhash.h:/usr/include/xxhash.h"
  "xxh3.h:/usr/include/xxh3.h"
)
# CMake config folders: host folder -> place in the overlay (same path relative to the prefix, so
# the configs' own "three folders up" prefix computation lands on DIR).
configs=(
  "/usr/share/eigen3/cmake:share/eigen3/cmake"
  "/usr/lib/cmake/FastFloat:lib/cmake/FastFloat"
  "/usr/lib/cmake/doctest:lib/cmake/doctest"
  "/usr/share/cmake/nlohmann_json:share/cmake/nlohmann_json"
  "/usr/share/cmake/glm:share/cmake/glm"
)

mkdir -p "$dir/include"
for entry in "${headers[@]}"; do
  name=${entry%%:*}; src=${entry#*:}
  if [ ! -e "$src" ]; then
    echo "emscripten-overlay: $src is missing (scripts/setup.sh installs it)" >&2
    exit 1
  fi
  ln -sfn "$src" "$dir/include/$name"
done

for entry in "${configs[@]}"; do
  src=${entry%%:*}; dst=$dir/${entry#*:}
  if [ ! -d "$src" ]; then
    echo "emscripten-overlay: $src is missing (scripts/setup.sh installs it)" >&2
    exit 1
  fi
  rm -rf "$dst"
  mkdir -p "$dst"
  cp -L "$src"/*.cmake "$dst"/
  # "/usr" and "/usr/..." literals (install prefix, "/usr move" checks) -> the overlay.
  sed -i -e "s#\"/usr\"#\"$dir\"#g" -e "s#\"/usr/#\"$dir/#g" "$dst"/*.cmake
done

# Nothing may still name the host's include folder.
if grep -rn '/usr/include' "$dir/share" "$dir/lib" >&2; then
  echo "emscripten-overlay: a config still names /usr/include" >&2
  exit 1
fi
echo "$dir"
