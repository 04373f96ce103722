#!/usr/bin/env bash
# Rebuilds the default motion database data/default.s2mdb from ../shared/data/bandai:
# every ds1 take, plus the takes with ids 001-003 of every (content, style) pair of ds2, which
# covers all 24 contents and 19 styles. Commit the result only when its content changes.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
for n in 1 2; do
  cmake -DARCHIVE=../shared/data/bandai/ds$n.tar.xz -DDEST=build/data/ds$n -P tests/unpack.cmake
done
ds1=build/data/ds1/dataset/Bandai-Namco-Research-Motiondataset-1/data
ds2=build/data/ds2/dataset/Bandai-Namco-Research-Motiondataset-2/data
[ -d "$ds1" ] && [ -d "$ds2" ] || { echo "build-default-db: ../shared/data/bandai is needed" >&2; exit 1; }
mapfile -t picked < <(ls "$ds2" | grep -E '_00[123]\.bvh$' | sed "s#^#$ds2/#")
build/bin/s2m build-db --bvh "$ds1" "${picked[@]}" --out data/default.s2mdb
ls -l data/default.s2mdb >&2
