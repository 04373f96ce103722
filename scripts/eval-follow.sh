#!/usr/bin/env bash
# The trajectory-following evaluation (README "Trajectory following"; the paper's appendix B and
# Table 2): wave, circle and square, each followed from 50 seed poses of the test takes (seed 0).
# Two databases are measured:
#   locomotion  every train-split take of the forward-locomotion contents (walk, walk turns, run,
#               dash) of ../shared/data/bandai, built here into build/eval/locomotion.s2mdb
#   learned     the same takes with the learned matching feature (data/learned_encoder.safetensors,
#               tools/train/learned_feature.py; weight S2M_LEARNED_WEIGHT, default 1), into
#               build/eval/locomotion-learned.s2mdb: the protocol with and without it
#   default     data/default.s2mdb, the committed default (its test-split clips are not searched)
# Prints the three markdown tables; JSON in build/eval/follow-{locomotion,learned,default}.json.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
cmake --build build --target s2m_eval_follow >/dev/null
for n in 1 2; do
  cmake -DARCHIVE=../shared/data/bandai/ds$n.tar.xz -DDEST=build/data/ds$n -P tests/unpack.cmake
done
ds1=build/data/ds1/dataset/Bandai-Namco-Research-Motiondataset-1/data
ds2=build/data/ds2/dataset/Bandai-Namco-Research-Motiondataset-2/data
[ -d "$ds1" ] && [ -d "$ds2" ] || { echo "eval-follow: ../shared/data/bandai is needed" >&2; exit 1; }
mkdir -p build/eval
# Train split only (data README): not youthful or musical, not ds2 ids that are multiples of 10,
# not ds1 id 002.
mapfile -t takes < <(ls "$ds1"/*.bvh "$ds2"/*.bvh | grep -E '_(walk|walk-turn-left|walk-turn-right|run|dash)_' |
  grep -vE '_(youthful|musical)_' | grep -vE 'dataset-2_.*_[0-9]*0\.bvh$' | grep -vE 'dataset-1_.*_002\.bvh$')
build/bin/s2m build-db --quiet --bvh "${takes[@]}" --out build/eval/locomotion.s2mdb
build/bin/s2m build-db --quiet --bvh "${takes[@]}" --learned-encoder data/learned_encoder.safetensors \
  --learned-weight "${S2M_LEARNED_WEIGHT:-1}" --out build/eval/locomotion-learned.s2mdb
for db in locomotion learned default; do
  path=build/eval/locomotion.s2mdb
  [ "$db" = learned ] && path=build/eval/locomotion-learned.s2mdb
  [ "$db" = default ] && path=data/default.s2mdb
  echo "### $db database ($path)"
  build/bin/s2m_eval_follow --db "$path" --takes build/data/ds1 build/data/ds2 --seeds 50 --seed 0 \
    --json "build/eval/follow-$db.json" "$@"
  echo
done
