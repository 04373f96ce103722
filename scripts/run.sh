#!/usr/bin/env bash
# The main job on the built-in defaults: installs what is missing, builds, and runs s2m.
# Until the story-to-motion pipeline lands, the main job is the foundation's: read a real take,
# write it back (out.bvh) and print its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
take=../shared/data/cmu-sample/131_03.bvh
build/bin/s2m convert --in "$take" --out out.bvh
build/bin/s2m info out.bvh
