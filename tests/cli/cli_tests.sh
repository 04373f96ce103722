#!/usr/bin/env bash
# cli_tests.sh TEST S2M WORKDIR [ARGS...]: one test of the s2m program (registered by CMake).
set -uo pipefail
test=$1 s2m=$2 work=$3
shift 3
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

case $test in
usage)
  fixtures=$1
  "$s2m" --help >/dev/null || fail "--help"
  "$s2m" --version | grep -Eq '^[0-9]+\.[0-9]+\.[0-9]+' || fail "--version"
  expect_error 2 "usage" "$s2m"
  expect_error 2 "usage" "$s2m" no-such-command
  expect_error 2 "usage" "$s2m" convert --out "$work/x.bvh"
  expect_error 2 "usage" "$s2m" info
  expect_error 2 "--unit" "$s2m" info --unit furlong "$fixtures/bvh/good/minimal.bvh"
  expect_error 2 "$work/x.fbx" "$s2m" convert --in "$fixtures/bvh/good/minimal.bvh" --out "$work/x.fbx"
  expect_error 2 "/nonexistent.bvh" "$s2m" info /nonexistent.bvh
  [ ! -e "$work/x.bvh" ] && [ ! -e "$work/x.fbx" ] || fail "an output file was left behind"
  ;;
info)
  fixtures=$1
  "$s2m" info "$fixtures/bvh/good/minimal.bvh" >"$work/info.json" || fail "info exited $?"
  node -e '
    const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
    const ok = j.joints === 3 && j.frames === 3 && j.fps === 30 && j.channels === 12 &&
               j.meters_per_unit === 0.01 && j.joint_names.join() === "Hips,Spine,Leg";
    if (!ok) { console.error("unexpected info:", j); process.exit(1); }' "$work/info.json" || fail "info JSON"
  ;;
malformed)
  fixtures=$1
  n=0
  for bad in "$fixtures"/bvh/bad/*.bvh; do
    for cmd in "convert --in $bad --out $work/out.bvh" "info $bad"; do
      # shellcheck disable=SC2086
      expect_error 2 "$(printf '%s' "$bad" | sed 's/[.[\*^$()+?{}|]/\\&/g'):[0-9]+" "$s2m" $cmd
    done
    [ -z "$(ls -A "$work" | grep -v -e '^out$' -e '^err$')" ] || fail "$bad left files behind: $(ls "$work")"
    n=$((n + 1))
  done
  [ "$n" -ge 20 ] || fail "only $n malformed fixtures"
  echo "$n malformed fixtures: exit 2, file:line error, no output"
  ;;
convert_fixtures)
  fixtures=$1
  for good in "$fixtures"/bvh/good/*.bvh; do
    out="$work/$(basename "$good")"
    "$s2m" convert --in "$good" --out "$out" || fail "convert $good"
    "$s2m" convert --in "$out" --out "$out.again.bvh" || fail "convert $out"
    cmp -s "$out" "$out.again.bvh" || fail "converting twice changed $good"
  done
  ;;
convert_realdata)
  ds1=$1/dataset/Bandai-Namco-Research-Motiondataset-1/data cmu=$2
  n=0
  for take in "$ds1"/*.bvh "$cmu"/*.bvh; do
    [ -f "$take" ] || continue
    "$s2m" convert --in "$take" --out "$work/$(basename "$take")" || fail "convert $take"
    n=$((n + 1))
  done
  echo "converted $n takes"
  ;;
build_db)
  fixtures=$1 cmu=$2
  # Another skeleton with a manifest (CMU takes: LeftAnkle, lhand, ... found by joint role).
  if [ -d "$cmu" ]; then
    cat >"$work/manifest.json" <<'JSON'
{"131_01.bvh": {"content": "walk", "text": "start, walk, stop"},
 "131_02.bvh": {"content": "walk", "style": "normal"},
 "131_03.bvh": {"content": "hop", "text": "start, hop, stop"}}
JSON
    "$s2m" build-db --quiet --bvh "$cmu" --manifest "$work/manifest.json" --out "$work/cmu.s2mdb" || fail "build-db cmu"
    "$s2m" info --db "$work/cmu.s2mdb" >"$work/cmu.json" || fail "info --db"
    node -e '
      const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
      const ok = j.clips === 3 && j.fps === 120 && j.joints === 31 && j.contents.walk === 2 && j.contents.hop === 1 &&
                 j.feature_dimension === 45 && j.frames > 1000;
      if (!ok) { console.error("unexpected database info:", j); process.exit(1); }' "$work/cmu.json" || fail "info --db JSON"
    expect_error 2 "$cmu/131_01.bvh" "$s2m" build-db --bvh "$cmu" --out "$work/x.s2mdb"      # no labels
    printf '{"131_01.bvh": {"content": 7}}' >"$work/bad.json"
    expect_error 2 "$work/bad.json: /131_01.bvh/content" "$s2m" build-db --bvh "$cmu" --manifest "$work/bad.json" --out "$work/x.s2mdb"
    printf '{"131_01.bvh": ' >"$work/broken.json"
    expect_error 2 "$work/broken.json" "$s2m" build-db --bvh "$cmu" --manifest "$work/broken.json" --out "$work/x.s2mdb"
    # Two skeletons in one database.
    cp "$fixtures/bvh/good/minimal.bvh" "$work/dataset-1_walk_normal_001.bvh"
    expect_error 2 "$work/dataset-1_walk_normal_001.bvh" "$s2m" build-db --bvh "$cmu" "$work/dataset-1_walk_normal_001.bvh" \
      --manifest "$work/manifest.json" --out "$work/x.s2mdb"
    [ ! -e "$work/x.s2mdb" ] || fail "a failed build-db left its output"
    # A corrupt database: exit 2 with file@offset.
    head -c 1000 "$work/cmu.s2mdb" >"$work/cut.s2mdb"
    expect_error 2 "$work/cut.s2mdb@[0-9]+" "$s2m" info --db "$work/cut.s2mdb"
  fi
  expect_error 2 "/nonexistent" "$s2m" build-db --bvh /nonexistent --out "$work/x.s2mdb"
  expect_error 2 "$fixtures/bvh/bad/binary.bvh" "$s2m" build-db --bvh "$fixtures/bvh/bad" --out "$work/x.s2mdb"
  ;;
build_db_learned)
  ds1=$1/dataset/Bandai-Namco-Research-Motiondataset-1/data data=$2 cmu=$3
  enc=$data/learned_encoder.safetensors
  if [ -d "$ds1" ]; then
    "$s2m" build-db --quiet --bvh "$ds1/dataset-1_walk_normal_001.bvh" "$ds1/dataset-1_run_normal_001.bvh" \
      --learned-encoder "$enc" --learned-weight 0.5 --out "$work/learned.s2mdb" || fail "build-db --learned-encoder"
    "$s2m" info --db "$work/learned.s2mdb" >"$work/learned.json" || fail "info --db learned"
    node -e '
      const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
      const g = j.feature_groups.find(g => g.name === "learned");
      const ok = g && g.dimension === 16 && g.weight === 0.5 && j.feature_dimension === 45 + 16 && j.clips === 2 &&
                 /Learned feature: learned_encoder.safetensors/.test(j.provenance);
      if (!ok) { console.error("unexpected database info:", j); process.exit(1); }' "$work/learned.json" || fail "info --db learned JSON"
    expect_error 2 "--learned-weight" "$s2m" build-db --bvh "$ds1/dataset-1_walk_normal_001.bvh" --learned-encoder "$enc" \
      --learned-weight -1 --out "$work/x.s2mdb"
  fi
  expect_error 2 "$work/none.safetensors" "$s2m" build-db --bvh "$cmu" --learned-encoder "$work/none.safetensors" --out "$work/x.s2mdb"
  printf 'not a safetensors file' >"$work/bad.safetensors"
  expect_error 2 "$work/bad.safetensors@0" "$s2m" build-db --bvh "$cmu" --learned-encoder "$work/bad.safetensors" --out "$work/x.s2mdb"
  if [ -d "$cmu" ]; then
    printf '{"131_01.bvh": {"content": "walk"}, "131_02.bvh": {"content": "walk"}, "131_03.bvh": {"content": "hop"}}' >"$work/manifest.json"
    # The CMU skeleton has no "Spine": the encoder cannot read it.
    expect_error 2 "$enc" "$s2m" build-db --bvh "$cmu" --manifest "$work/manifest.json" --learned-encoder "$enc" --out "$work/x.s2mdb"
  fi
  [ ! -e "$work/x.s2mdb" ] || fail "a failed build-db left its output"
  ;;
*) fail "unknown test $test" ;;
esac
